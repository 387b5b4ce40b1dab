# keel-render (tools/keel-render/): SDL2 (window), EGL (headless, Mesa surfaceless), the GL
# entry points from libglvnd's libOpenGL, PNG screenshots.
LDLIBS_keel_render += -lSDL2 -lEGL -lOpenGL -lpng

# The pictures in docs/render/ are the ones tests/render/render_test.sh makes and checks.
.PHONY: render-docs
render-docs: $(BIN)/keel-render $(BIN)/keel
	@KEEL_BIN=$(CURDIR)/$(BIN) KEEL_BUILD=$(CURDIR)/$(BUILD) bash tests/render/render_test.sh >/dev/null
	@mkdir -p docs/render
	@for n in periscope-ss2 periscope-ss6 undersea-50 plan; do cp $(BUILD)/render-test/$$n.png docs/render/$$n.png; done
	@# The torpedo attack's plan at 300 s (tests/render/render_weapons_test.sh checks this picture's track).
	@$(BIN)/keel batch --scenario config/scenarios/torpedo-attack.toml --out $(BUILD)/render-test/ta.csv \
	  --tracks $(BUILD)/render-test/ta-tracks.csv --quiet >/dev/null
	@LIBGL_ALWAYS_SOFTWARE=1 $(BIN)/keel-render --view plan --state $(BUILD)/render-test/ta.csv \
	  --tracks $(BUILD)/render-test/ta-tracks.csv --at 300 --plan-range 6500 --screenshot docs/render/plan-torpedo-attack.png >/dev/null
	@echo "docs/render/: periscope-ss2 periscope-ss6 undersea-50 plan plan-torpedo-attack"
