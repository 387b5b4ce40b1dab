# The last periscope mark (kernel::sensors::MarkReadout): an observation {t, bearing, bearing_sigma, range, range_sigma, source, contact}.
# Matches keel_msgs::msg::dds_::MarkReadout_ (net/idl/sensor_readout.idl).
uint8 valid  # 1 once a mark was made
uint8 tracker  # the contact's tracker number 1..16
uint8 source  # 1 periscope, 2 sonar
uint8 range_valid  # 1 when the stadimeter gave a range
int64 t_ns  # simulated time of the mark
float64 bearing_deg  # true bearing
float64 bearing_sigma_deg
float64 range_m  # stadimeter range
float64 range_sigma_m
uint64 contact  # the contact's exercise id (site << 32 | application << 16 | entity)
