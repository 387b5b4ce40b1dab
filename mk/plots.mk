# make plots: regenerates docs/plots/*.png, the plots of the shipped scenarios, from
# keel batch runs (tools/plot: Debian's python3-matplotlib). Crew scenarios get a key file
# made for the run (keel keygen, in a temporary directory).
PLOT_SCENARIOS ?= turning-circle-20deg-150rpm dive-stern-planes dive-and-surface emergency-blow-50m \
                  crew_single_operator periscope-depth surfaced-sea-state-5 \
                  $(patsubst config/scenarios/%.toml,%,$(wildcard config/scenarios/weapon*.toml config/scenarios/torpedo*.toml))
.PHONY: plots
plots: deps
	@$(MAKE) --no-print-directory $(BIN)/keel
	@mkdir -p docs/plots
	@set -e; tmp=$$(mktemp -d); trap 'rm -rf "$$tmp"' EXIT; \
	  $(BIN)/keel keygen "$$tmp/keys.toml" --station 1:plot-1 --station 2:plot-2 --station 3:plot-3 >/dev/null; \
	  for s in $(sort $(PLOT_SCENARIOS)); do \
	    $(BIN)/keel batch --scenario config/scenarios/$$s.toml --crew-keys "$$tmp/keys.toml" --out "$$tmp/$$s.csv" --quiet >/dev/null; \
	    tools/plot "$$tmp/$$s.csv" -o docs/plots/$$s.png --title "$$s: $$(sed -n 's/^description = "\(.*\)"/\1/p' config/scenarios/$$s.toml)"; \
	    echo "  PLOT docs/plots/$$s.png"; \
	  done; \
	  $(BIN)/keel batch --demo --run-dir "$$tmp/demo" --rate 50 --out "$$tmp/demo.csv" --quiet >/dev/null; \
	  tools/plot "$$tmp/demo.csv" -o docs/plots/demo-crew.png --title "make run's demo crew (keel batch --demo): 18 m, 090; 045; 60 m, 180"; \
	  echo "  PLOT docs/plots/demo-crew.png"
