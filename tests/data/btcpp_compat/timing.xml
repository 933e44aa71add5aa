<root BTCPP_format="4">
  <!-- BT.CPP examples/t04_reactive_sequence.cpp and t05_crossdoor.cpp (built-ins instead of
       their custom nodes): ReactiveSequence, Sleep, Delay, Timeout, RetryUntilSuccessful,
       Fallback, Repeat, and a _while on a running node. -->
  <BehaviorTree ID="MainTree">
    <Sequence>
      <Script code="tries := 0; done := false"/>
      <ReactiveSequence>
        <ScriptCondition code="!done"/>
        <Sequence>
          <Sleep msec="100"/>
          <Delay delay_msec="50">
            <Script code="after_delay := true"/>
          </Delay>
        </Sequence>
      </ReactiveSequence>
      <Timeout msec="500">
        <Sleep msec="200"/>
      </Timeout>
      <Fallback>
        <Timeout msec="50">
          <Sleep msec="1000"/>
        </Timeout>
        <Script code="timed_out := true"/>
      </Fallback>
      <RetryUntilSuccessful num_attempts="5">
        <Sequence>
          <Script code="tries += 1"/>
          <ScriptCondition code="tries &gt;= 3"/>
        </Sequence>
      </RetryUntilSuccessful>
      <Repeat num_cycles="3">
        <Script code="tries += 10"/>
      </Repeat>
    </Sequence>
  </BehaviorTree>
</root>
