# One torpedo tube (net/idl/weapons_readout.idl TubeReadout_, kernel/weapons/readout.hpp).
uint8 state
uint8 weapon
uint8 reserved
uint8 reserved2
float32 remaining_s
