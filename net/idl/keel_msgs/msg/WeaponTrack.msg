# One own weapon in flight (net/idl/weapons_readout.idl WeaponTrack_, kernel/weapons/readout.hpp).
uint16 site
uint16 application
uint16 entity
uint8 kind
uint8 tube
float64 north_m
float64 east_m
float64 up_m
float64 heading_deg
float64 speed_kn
