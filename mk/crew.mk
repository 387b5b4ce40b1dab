# Compiles config/crew.toml into the binary as the embedded default crew configuration.
GEN_SRCS += $(GEN)/config/embedded_crew_config.cpp
GEN_HDRS += $(GEN)/config/embedded_crew_config.cpp

$(GEN)/config/embedded_crew_config.cpp: config/crew.toml mk/crew.mk
	@mkdir -p $(@D)
	@{ echo '// Generated from config/crew.toml by mk/crew.mk. Do not edit.'; \
	   echo 'namespace keel::config { extern const char* const kEmbeddedCrewConfig; const char* const kEmbeddedCrewConfig = R"KEELTOML('; \
	   cat $<; echo ')KEELTOML"; }'; } > $@
