# The crew master state: every control position, ordered and actual course/depth/speed,
# role holders, alarms, every station's status. DDS topic rt/keel/master_state (ROS 2
# /keel/master_state), reliable, transient local, keep last 1: a late joiner gets the
# current state at once. Matches net/idl/master_state.idl (keel_msgs::msg::dds_::MasterState_).
uint8 FIELD_COUNT=40
uint8 MAX_ROLES=8
uint8 MAX_STATIONS=33
uint8 NO_STATION=255
uint8 AUTOHELM_HOLDER=254
uint32 ALARM_CONSOLE_LOST=1
uint32 ALARM_INPUTS_REFUSED=2
uint32 ALARM_AUTOHELM_ENGAGED=4
uint32 ALARM_BENCH_MODE=8
uint32 ALARM_NO_KEYS=16
uint32 ALARM_LOG_WRITE_FAILED=32
uint32 ALARM_OWN_SHIP_HIT=64
uint32 ALARM_DIS_SEND_FAILED=128
uint32 ALARM_DEADLINE_MISSED=256
uint32 ALARM_CAN_BUS_OFF=512

uint64 tick
int64 t_sample_ns
uint64 control_generation
float64[40] controls
float64 ordered_course_deg
float64 ordered_depth_m
float64 ordered_speed_kn
float64 course_deg
float64 depth_m
float64 speed_kn
uint8[8] holder
uint32 alarms
uint8 lost_station
uint8 station_count
uint64 refused_total
StationStatus[33] stations
SensorReadout sensors
WeaponsReadout weapons
