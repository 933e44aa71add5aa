cases:
  - name: gate_closed_fails
    file: fails.xml
    ticks:
      - expect_status: FAILURE
  - name: wrong_expectation
    file: fails.xml
    setup: { gate: true }
    ticks:
      - expect_status: SUCCESS
