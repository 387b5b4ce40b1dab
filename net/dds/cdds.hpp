// Internal to net/dds: the Cyclone DDS C API and the idlc-generated types, with short C++
// names. Only net/ includes this (STYLE.md: only net/ includes Cyclone DDS headers).
#pragma once
#pragma GCC system_header  // generated C headers: not held to Keel's C++ warning set

#include <dds/dds.h>

#include "net/idl/control_input.h"
#include "net/idl/kernel_health.h"
#include "net/idl/master_state.h"
#include "net/idl/refusal_count.h"
#include "net/idl/remote_entity.h"
#include "net/idl/sonar_waterfall.h"
#include "net/idl/station_status.h"
#include "net/idl/vehicle_state.h"

namespace keel::net::dds {

using VehicleStateMsg = keel_msgs_msg_dds__VehicleState_;
using MasterStateMsg = keel_msgs_msg_dds__MasterState_;
using RemoteEntityMsg = keel_msgs_msg_dds__RemoteEntity_;
using ControlInputMsg = keel_msgs_msg_dds__ControlInput_;
using KernelHealthMsg = keel_msgs_msg_dds__KernelHealth_;
using RefusalCountMsg = keel_msgs_msg_dds__RefusalCount_;
using StationStatusMsg = keel_msgs_msg_dds__StationStatus_;
using SonarWaterfallMsg = keel_msgs_msg_dds__SonarWaterfall_;

}  // namespace keel::net::dds
