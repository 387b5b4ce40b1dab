# make plots: regenerates docs/plots/*.png, the plots of the shipped scenarios, from
# keel batch runs (tools/plot: Debian's python3-matplotlib). Crew scenarios get a key file
# made for the run (keel keygen, in a temporary directory).
PLOT_SCENARIOS ?= turning-circle-20deg-150rpm dive-stern-planes dive-and-surface emergency-blow-50m \
                  crew_single_operator periscope-depth surfaced-sea-state-5 \
                  torpedo-attack harpoon-strike tomahawk-strike tma-attack tma-sonar-attack
.PHONY: plots
plots: deps
	@$(MAKE) --no-print-directory $(BIN)/keel
	@mkdir -p docs/plots
	@set -e; tmp=$$(mktemp -d); trap 'rm -rf "$$tmp"' EXIT; \
	  $(BIN)/keel keygen "$$tmp/keys.toml" --station 1:plot-1 --station 2:plot-2 --station 3:plot-3 >/dev/null; \
	  for s in $(sort $(PLOT_SCENARIOS)); do \
	    $(BIN)/keel batch --scenario config/scenarios/$$s.toml --crew-keys "$$tmp/keys.toml" --out "$$tmp/$$s.csv" --tracks "$$tmp/$$s.tracks.csv" --quiet >/dev/null; \
	    tools/plot "$$tmp/$$s.csv" --tracks "$$tmp/$$s.tracks.csv" -o docs/plots/$$s.png --title "$$s: $$(sed -n 's/^description = "\(.*\)"/\1/p' config/scenarios/$$s.toml)"; \
	    echo "  PLOT docs/plots/$$s.png"; \
	  done; \
	  $(BIN)/keel batch --demo --run-dir "$$tmp/demo" --rate 50 --out "$$tmp/demo.csv" --tracks "$$tmp/demo.tracks.csv" --quiet >/dev/null; \
	  tools/plot "$$tmp/demo.csv" --tracks "$$tmp/demo.tracks.csv" -o docs/plots/demo-crew.png --title "make run's demo crew (keel batch --demo): periscope depth, marks, torpedo on the merchant"; \
	  echo "  PLOT docs/plots/demo-crew.png"
