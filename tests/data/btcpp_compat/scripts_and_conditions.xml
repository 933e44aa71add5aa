<root BTCPP_format="4" >
  <!-- BT.CPP examples/t09_scripting.cpp and tests/gtest_preconditions.cpp:
       Script with escaped operators, enums-free arithmetic, strings, and the
       _skipIf/_successIf/_failureIf/_while/_onSuccess/_onFailure/_post attributes. -->
  <BehaviorTree ID="MainTree">
    <Sequence>
      <Script code=" msg:='hello world'; A:=3; B:=3.5; C:=true "/>
      <Script code=" both := (A==3) &amp;&amp; C ; less := A &lt; B ; ge := B &gt;= 3 "/>
      <Script code=" tern := (A &gt; 2) ? 'big' : 'small' "/>
      <AlwaysSuccess _skipIf="A != 3" _onSuccess="ran_a := true"/>
      <AlwaysSuccess _skipIf="A == 3" _onSuccess="ran_b := true"/>
      <AlwaysFailure _successIf="C"/>
      <Inverter>
        <AlwaysSuccess _failureIf="C" _onSuccess="not_reached := true"/>
      </Inverter>
      <ForceSuccess>
        <AlwaysFailure _onFailure="failed_seen := true" _post="post_count := 1"/>
      </ForceSuccess>
      <AlwaysSuccess _while="false" _onSuccess="while_ran := true"/>
      <Precondition if="A &gt; 1" else="FAILURE">
        <Script code="precondition_passed := true"/>
      </Precondition>
      <ScriptCondition code="msg == 'hello world' &amp;&amp; B &gt; 3.0"/>
    </Sequence>
  </BehaviorTree>
</root>
