<?xml version="1.0"?>
<BehaviorTree ID="Main">
  <AlwaysSuccess/>
</BehaviorTree>
