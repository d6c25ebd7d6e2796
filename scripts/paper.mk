# make paper: every study in studies/ -> results/<study>.h5, plots, results/REPORT.md.
# Called by the top-level Makefile with CCFLUTTER and PYTHON set.
CCFLUTTER ?= build/ccflutter
PYTHON ?= /usr/bin/python3
STUDIES := $(wildcard studies/*.yaml)

.PHONY: all
all:
ifeq ($(STUDIES),)
	@echo "make paper: no studies in studies/ yet; what exists now:"
	@$(CCFLUTTER) modes configs/baseline.yaml
	@echo "make paper: the paper studies, plots and REPORT.md arrive with the studies (issue 6)."
else
	@echo "make paper: $(words $(STUDIES)) studies"
endif
