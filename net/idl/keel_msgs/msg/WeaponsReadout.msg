# The weapons' part of the master state (net/idl/weapons_readout.idl WeaponsReadout_):
# tubes, remaining load, fire control, last refusal.
uint8 MAX_TUBES=8
uint32 ALARM_OWN_SHIP_HIT=1
uint32 ALARM_WIRE_CUT=2
uint8 MAX_SHOWN_FLIGHTS=16

uint8 tube_count
uint8 last_refusal
uint8 solution_valid
uint8 solution_source
uint8 fc_valid
uint8 fc_in_range
uint8 damage
uint8 reserved
uint32 alarms
uint16[4] stowed
uint32 launched
uint32 in_flight
uint32 detonations
uint32 hits
uint32 refusals
uint32 own_hits
TubeReadout[8] tubes
float64 solution_bearing_deg
float64 solution_range_m
float64 solution_course_deg
float64 solution_speed_kn
float64 target_bearing_deg
float64 target_range_m
float64 aob_deg
float64 lead_deg
float64 gyro_deg
float64 torpedo_course_deg
float64 run_time_s
uint8 flights_shown
WeaponTrack[16] flights
