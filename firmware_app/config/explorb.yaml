# explorb onboard configuration. Every key is optional; the values here are the defaults.
# A wrong key, type or range stops the program with exit code 2 and a message naming the entry.
run:
  duration_s: 3.0          # how long --self-check runs, s (0..86400); without --self-check 0 = until Ctrl-C
realtime:
  lock_memory: true        # mlockall(MCL_CURRENT|MCL_FUTURE) at start-up (warns if refused)
  prefault_heap_mib: 64    # heap touched at start-up so later allocations never page-fault, MiB (0..4096)
  sched_fifo: true         # give workers the task table's SCHED_FIFO priorities (warns if refused)
  cpu_affinity: true       # pin workers to the task table's CPUs (warns if refused)
  cpu_latency_qos: true    # hold /dev/cpu_dma_latency at 0 us: no deep CPU idle states (warns if refused)
dds:
  domain_id: 0             # DDS domain, 0..232
  deployment_xml: ""       # Cyclone XML fragment or file:// URI over the embedded localhost-only
                           # configuration; CYCLONEDDS_URI, if set, is applied after it
demo:
  payload_kib: 64          # size of each payload of the demo pipeline, KiB (1..16384)
