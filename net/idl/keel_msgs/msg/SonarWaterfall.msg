# One passive sonar waterfall row (bearing-time history): the broadband level in each
# true-bearing bin at t_sample_ns, one row every waterfall_interval_s. Bin b covers true
# bearings [b * bin_width_deg, (b + 1) * bin_width_deg); levels in dB re 1 uPa.
# DDS topic rt/keel/sonar_waterfall (ROS 2 /keel/sonar_waterfall), reliable, transient
# local, keep last 64 per own ship (DDS key: site, application, entity; a .msg cannot mark
# keys, so a ROS reader sees every boat's rows on one stream).
# Matches net/idl/sonar_waterfall.idl (keel_msgs::msg::dds_::SonarWaterfall_).
uint16 BINS=180
uint16 HISTORY_DEPTH=64

int64 t_sample_ns
uint64 seq
uint16 site
uint16 application
uint16 entity
float32 interval_s
float32 bin_width_deg
float32 beamwidth_deg
float32 own_heading_deg
float32 noise_db
float32[180] level_db
