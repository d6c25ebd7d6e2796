# make paper: every study in studies/ -> results/<study>.h5, plots in results/plots/,
# results/REPORT.md generated from the HDF5 files alone, an explorer page results/<study>.html per
# study (scripts/explore.py) and results/index.html linking the pages and the report. Incremental: a study reruns only when
# its YAML, a base it reads, a table it references or the executable changed (depfiles written by
# `ccflutter run --depfile`); inside a run the case cache recomputes only changed cases.
# Called by the top-level Makefile with CCFLUTTER and PYTHON set.
CCFLUTTER ?= build/ccflutter
PYTHON ?= /usr/bin/python3
STUDIES := $(wildcard studies/*.yaml)
RESULTS := $(patsubst studies/%.yaml,results/%.h5,$(STUDIES))
PAGES := $(patsubst studies/%.yaml,results/%.html,$(STUDIES))
EXPLORER := scripts/explore.py $(wildcard scripts/explore/*) package-lock.json
DEPDIR := results/.deps

# Outcome tables as CSV (docs/OUTCOMES.md): results/tables/<study>_{modes,cases,events}.csv, and the
# design tables of search/refine studies (<study>_{tasks,search,refine}.csv).
TABLES := $(patsubst studies/%.yaml,results/tables/%_modes.csv,$(STUDIES))

.PHONY: all
all: results/REPORT.md results/index.html $(TABLES) results/plots/.design_stamp
	@echo "make paper: $(words $(RESULTS)) result files, plots in results/plots/, report in results/REPORT.md, explorer in results/index.html, tables in results/tables/"

# Exit code 1 means some cases failed: the file is written with them marked, and the report
# shows them; anything else (invalid input, I/O) stops make.
results/%.h5: studies/%.yaml $(CCFLUTTER)
	@mkdir -p $(DEPDIR)
	@echo "run $<"
	@$(CCFLUTTER) run $< -o $@ -q --depfile $(DEPDIR)/$*.d; rc=$$?; \
	  if [ $$rc -ne 0 ] && [ $$rc -ne 1 ]; then exit $$rc; fi

results/plots/.stamp: $(RESULTS) scripts/plot_study.py
	@mkdir -p results/plots
	@$(PYTHON) scripts/plot_study.py $(RESULTS) -o results/plots > results/plots/index.txt
	@touch $@

results/REPORT.md: $(RESULTS) results/plots/.stamp scripts/make_report.py scripts/claims.yaml
	@$(PYTHON) scripts/make_report.py --results results --plots results/plots -o $@ --json results/REPORT.json

results/%.html: results/%.h5 $(EXPLORER)
	@$(PYTHON) scripts/explore.py $< -o $@ > /dev/null

results/index.html: $(PAGES)
	@$(PYTHON) scripts/explore.py --index $@ --report REPORT.md $(RESULTS) > /dev/null

results/tables/%_modes.csv: results/%.h5 $(CCFLUTTER)
	@mkdir -p results/tables
	@for t in $$($(CCFLUTTER) table $< --list | tac); do \
	  $(CCFLUTTER) table $< --csv --table $$t > results/tables/$*_$$t.csv.tmp && mv results/tables/$*_$$t.csv.tmp results/tables/$*_$$t.csv || exit 1; done

# Trends, maps, search, boundary and envelope plots from the outcome tables (scripts/plot_design.py).
results/plots/.design_stamp: $(RESULTS) scripts/plot_design.py
	@mkdir -p results/plots
	@$(PYTHON) scripts/plot_design.py auto $(RESULTS) -o results/plots > results/plots/design_index.txt
	@# the Goland envelope with a stated limit: 1.15 V_D for an assumed dive speed V_D = 105 m/s EAS
	@$(PYTHON) scripts/plot_design.py envelope results/design_envelope_goland.h5 --limit-eas 120.75 \
	  --limit-label "1.15 V_D (V_D = 105 m/s EAS, assumed)" \
	  -o results/plots/design_envelope_goland_design_envelope.png >> results/plots/design_index.txt
	@touch $@

-include $(wildcard $(DEPDIR)/*.d)
