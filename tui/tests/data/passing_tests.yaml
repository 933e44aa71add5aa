cases:
  - name: gate_open_runs_the_work
    file: fails.xml
    setup: { gate: true }
    ticks:
      - expect_status: RUNNING
      - expect_status: RUNNING
      - expect_status: SUCCESS
        expect_counters: { work_starts: 1, gate_ticks: 1 }   # a Sequence does not re-tick a passed child
