# Keel kernel tick statistics, refusal counters and DDS I/O counters. DDS topic
# rt/keel/health (ROS 2 /keel/health), reliable, transient local, keep last 1.
# Matches net/idl/kernel_health.idl (keel_msgs::msg::dds_::KernelHealth_).
uint8 MAX_REFUSALS=32
uint8 PHASE_COUNT=5
uint8 LATENESS_BUCKETS=16

int64 t_sample_ns
uint64 tick
float64 rate_hz
uint64 overruns
uint64 skipped_slots
int64 max_lateness_ns
int64 last_lateness_ns
int64 max_tick_ns
int64 max_tick_cpu_ns
uint64 max_inputs_per_tick
int64[5] phase_max_ns
int64[5] phase_total_ns
uint64[16] lateness_hist
uint64 inputs
uint64 refused_total
uint8 refusal_count
RefusalCount[32] refusals
uint64 dds_samples_written
uint64 dds_ring_dropped
uint64 dds_write_errors
uint64 dds_control_received
uint64 dds_control_dropped
bool log_write_failed
uint64 log_dropped_records
