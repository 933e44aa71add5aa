<?xml version="1.0" encoding="UTF-8"?>
<!--
  The wave plugin's tree (examples/plugin-wave): wait until a human who came to the table
  leaves without a drink, then wave at them.

  KeepRunningUntilFailure(Inverter(HumanLeftWithoutDrink)) stays RUNNING while nobody left
  dry (one check per tick) and fails once someone did; the Fallback then runs Wave.

  Run it with the plugin's binary over scenarios/approach-then-leave.yaml (docs/plugins.md).
-->
<root BTCPP_format="4" main_tree_to_execute="WaveGoodbye">
  <BehaviorTree ID="WaveGoodbye">
    <Fallback name="wave_goodbye">
      <KeepRunningUntilFailure name="wait_until_left">
        <Inverter name="nobody_left_dry">
          <HumanLeftWithoutDrink name="left_without_drink" threshold="0.5"/>
        </Inverter>
      </KeepRunningUntilFailure>
      <Wave name="wave" amplitude="0.08" period="1.2" cycles="2"/>
    </Fallback>
  </BehaviorTree>
</root>
