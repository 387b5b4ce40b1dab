# keel-render (tools/keel-render/): SDL2 (window), EGL (headless, Mesa surfaceless), the GL
# entry points from libglvnd's libOpenGL, PNG screenshots.
LDLIBS_keel_render += -lSDL2 -lEGL -lOpenGL -lpng

# The pictures in docs/render/ are the ones tests/render/render_test.sh makes and checks.
.PHONY: render-docs
render-docs: $(BIN)/keel-render $(BIN)/keel
	@KEEL_BIN=$(CURDIR)/$(BIN) KEEL_BUILD=$(CURDIR)/$(BUILD) bash tests/render/render_test.sh >/dev/null
	@mkdir -p docs/render
	@for n in periscope-ss2 periscope-ss6 undersea-50 plan; do cp $(BUILD)/render-test/$$n.png docs/render/$$n.png; done
	@echo "docs/render/: periscope-ss2 periscope-ss6 undersea-50 plan"
