# Compiles config/sensors/sonar.toml into the binary (the default [sensors] file), so the
# sensors load from any working directory.
GEN_SRCS += $(GEN)/app/embedded_sensors.cpp
GEN_HDRS += $(GEN)/app/embedded_sensors.cpp

$(GEN)/app/embedded_sensors.cpp: config/sensors/sonar.toml mk/sensors.mk
	@mkdir -p $(@D)
	@{ echo '// Generated from config/sensors/sonar.toml by mk/sensors.mk. Do not edit.'; \
	   echo 'namespace keel::app { extern const char* const kEmbeddedSensorsFile; const char* const kEmbeddedSensorsFile = R"KEELTOML('; \
	   cat $<; echo ')KEELTOML"; }'; } > $@
