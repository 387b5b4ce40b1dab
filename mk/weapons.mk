# Compiles config/weapons/*.toml and config/missions/*.toml into the binary, so the weapon
# data and missions load from any working directory (app/weapons_setup.cpp).
WEAPON_FILES := $(sort $(wildcard config/weapons/*.toml) $(wildcard config/missions/*.toml))
GEN_SRCS += $(GEN)/app/embedded_weapons.cpp
GEN_HDRS += $(GEN)/app/embedded_weapons.cpp

$(GEN)/app/embedded_weapons.cpp: $(WEAPON_FILES) mk/weapons.mk
	@mkdir -p $(@D)
	@{ echo '// Generated from config/weapons/*.toml and config/missions/*.toml by mk/weapons.mk. Do not edit.'; \
	   echo '#include "app/weapons_setup.hpp"'; \
	   echo 'namespace keel::app {'; \
	   echo 'const EmbeddedFile kEmbeddedWeapons[] = {'; \
	   for f in $(WEAPON_FILES); do echo "{\"$$f\", R\"KEELTOML("; cat $$f; echo ')KEELTOML"},'; done; \
	   echo '};'; \
	   echo 'const size_t kEmbeddedWeaponCount = sizeof(kEmbeddedWeapons) / sizeof(kEmbeddedWeapons[0]);'; \
	   echo '}'; } > $@
