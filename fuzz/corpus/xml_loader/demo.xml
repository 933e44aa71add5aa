<?xml version="1.0"?>
<!-- A first tree to run before the pouring tree exists: a guarded task that repeats.
     Run it headless with a trace on stdout to see every status change.
     TestAction/TestCondition are the engine's scripted testing aids. -->
<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Main">
    <Repeat num_cycles="3">
      <ReactiveSequence name="guarded_task">
        <TestCondition id="human_present" value="{human_present}"/>
        <Fallback name="serve_or_wait">
          <SubTree ID="Serve" _autoremap="true"/>
          <TestAction id="wait" running="2"/>
        </Fallback>
      </ReactiveSequence>
    </Repeat>
  </BehaviorTree>

  <BehaviorTree ID="Serve">
    <Sequence name="serve">
      <TestAction id="grab" running="3"/>
      <TestAction id="pour" running="5"/>
      <Inverter>
        <AlwaysFailure/>
      </Inverter>
    </Sequence>
  </BehaviorTree>
</root>
