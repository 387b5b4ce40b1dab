# Compiles config/keel.toml into the binary as the embedded default configuration, and
# config/demo.toml (the demo's contacts) for keel run --demo.
GEN_SRCS += $(GEN)/app/embedded_config.cpp $(GEN)/app/embedded_demo.cpp
GEN_HDRS += $(GEN)/app/embedded_config.cpp $(GEN)/app/embedded_demo.cpp

$(GEN)/app/embedded_demo.cpp: config/demo.toml mk/embed.mk
	@mkdir -p $(@D)
	@{ echo '// Generated from config/demo.toml by mk/embed.mk. Do not edit.'; \
	   echo 'namespace keel::app { extern const char* const kEmbeddedDemo; const char* const kEmbeddedDemo = R"KEELTOML('; \
	   cat $<; echo ')KEELTOML"; }'; } > $@

$(GEN)/app/embedded_config.cpp: config/keel.toml mk/embed.mk
	@mkdir -p $(@D)
	@{ echo '// Generated from config/keel.toml by mk/embed.mk. Do not edit.'; \
	   echo 'namespace keel::app { extern const char* const kEmbeddedConfig; const char* const kEmbeddedConfig = R"KEELTOML('; \
	   cat $<; echo ')KEELTOML"; }'; } > $@

$(GEN)/%.cpp.o: $(GEN)/%.cpp
	@mkdir -p $(@D)
	$(CXX) $(CPPFLAGS) $(CXXFLAGS) -c $< -o $@
$(GEN)/%.c.o: $(GEN)/%.c
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(CFLAGS) -c $< -o $@
