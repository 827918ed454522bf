# One-command targets. `make test` and the dataset targets set up .venv/ themselves.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.datagen-installed
OUT    ?= out/tote
SCENES ?= 4

SHELF_OUT    ?= out/shelf
SHELF_SCENES ?= 6
SHELF_RESOLUTION ?= 612x512
SHELF_SPP    ?= 16

.PHONY: setup llvm test test-fast smoke bench bench-quick bench-reference bench-longrun bench-docs dataset shelf-dataset gallery clean distclean

setup: $(STAMP)

$(STAMP): pyproject.toml constraints.txt
	@bash tools/install_llvm.sh
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -c constraints.txt -e '.[test]'
	@touch $(STAMP)

llvm:
	@bash tools/install_llvm.sh

# Test files are spread over TEST_WORKERS processes (pytest-xdist, whole files: a module's rendered batch is made
# once); tests/conftest.py builds the bundled assets before they start. TEST_WORKERS=0: one process.
TEST_WORKERS ?= 2
test: setup
	$(BIN)/python -m pytest -q -n $(TEST_WORKERS) --dist loadfile

# the unit tier: no Mitsuba, under a minute
test-fast: setup
	$(BIN)/python -m pytest -q tests/unit

# Every recipe in scenes/ rendered small and checked by datagen's own verify; the independent checker of the
# optional test material (shared/ beside the checkout, or $$DATAGEN_TEST_MATERIAL) checks them too when present.
smoke: setup
	$(BIN)/python -m pytest -q -m smoke

# Every benchmark, then docs/benchmarks.md from bench/results.json. Under 30 min on 2 idle cores once the references
# are cached (2026-12-25: 23.9 min, one run on the idle machine); rendered cold they add about 13 min, the shelf's converged one 47
# (`make bench-reference`). Its two largest parts were cut to fit: the 2448x2048 peak-RSS render runs at 16 spp
# (the same peak as 64 spp, a third of the time: tools/bench_scale.py) and the shelf's arms repeat twice.
# References are stock Mitsuba `path`, cached in .cache/bench-references/ by a hash of what they render (scene dict,
# its files, datagen's BSDF plugins): changing the integrator, guides or denoiser keeps them. The shelf's is 1024 spp
# unless `make bench-reference` has cached a converged one, which bench then uses.
bench: setup
	PYTHONPATH=. $(BIN)/python tools/bench.py --resolution 96x96 --spp 16 --scenes 2
	PYTHONPATH=. $(BIN)/python tools/bench_scale.py --resolution 128x128 --spp 16 --scenes 3
	PYTHONPATH=. $(BIN)/python tools/bench_integrator.py --size 128 --reference-spp 2048 --max-spp 128
	PYTHONPATH=. $(BIN)/python tools/bench_clean.py --scene barrier
	PYTHONPATH=. $(BIN)/python tools/bench_clean.py --scene shelf --repeats 2
	PYTHONPATH=. $(BIN)/python tools/measure_rr_depth.py --depths 8,3 --repeats 3
	PYTHONPATH=. $(BIN)/python tools/bench_longrun.py
	PYTHONPATH=. $(BIN)/python tools/bench_docs.py

# A few minutes: the clean-image bench (its barrier scene at 128x128 against 2048 spp, the equal-noise bench's
# reference; the shelf at 306x256 against 512 spp), the equal-noise 2x2 at 128x128,
# a 200-scene long run. Writes bench/results.json only; `make bench-docs` turns it into docs/benchmarks.md.
bench-quick: setup
	PYTHONPATH=. $(BIN)/python tools/bench_clean.py --quick
	PYTHONPATH=. $(BIN)/python tools/measure_rr_depth.py --scene shelf --depths 8,3 --repeats 2
	PYTHONPATH=. $(BIN)/python tools/bench_integrator.py --size 128 --reference-spp 2048 --max-spp 128
	PYTHONPATH=. $(BIN)/python tools/bench_longrun.py --scenes 200

# Once, for make bench: the default shelf scene's converged reference (612x512, stock `path`, 8192 spp; about 45 min
# on 2 cores, cached as above). Without it the shelf's relMSE below about 0.01 is the 1024 spp reference's noise.
bench-reference: setup
	PYTHONPATH=. $(BIN)/python tools/bench_clean.py --scene shelf --reference-only --reference-spp 8192

# 1000 tiny scenes through the local pool with an injected bad asset and physics failure (part of `make bench`)
bench-longrun: setup
	PYTHONPATH=. $(BIN)/python tools/bench_longrun.py

bench-docs: setup
	PYTHONPATH=. $(BIN)/python tools/bench_docs.py

# A small default dataset: $(SCENES) tote scenes into $(OUT), then a contact sheet per scene.
dataset: setup
	$(BIN)/datagen render --recipe scenes/tote.yaml --scenes $(SCENES) --out $(OUT)
	$(BIN)/datagen preview $(OUT)

# The headline dataset: $(SHELF_SCENES) shelf scenes behind elastic bands (stereo, with and without bands, crops)
# into $(SHELF_OUT), then contact sheets, at 612x512 and 16 spp (the recipe's barrier_spp_factor: 64 where bands
# are seen), denoised: 41-66 s a scene here (AVX-512 / AVX2 machines), relMSE 0.0049 against an 8192 spp reference (docs/rendering.md, Samples
# behind the bands). The paper's images:
# make shelf-dataset SHELF_RESOLUTION=2448x2048 SHELF_SPP=64 (the recipe's own settings).
shelf-dataset: setup
	$(BIN)/datagen render --recipe scenes/shelf.yaml --scenes $(SHELF_SCENES) --out $(SHELF_OUT) \
		--resolution $(SHELF_RESOLUTION) --spp $(SHELF_SPP)
	$(BIN)/datagen preview $(SHELF_OUT)
	@echo "shelf dataset: $(SHELF_OUT)/scenes (previews in $(SHELF_OUT)/previews)"

# The README's gallery: 2 shelf, 2 tabletop and 2 tote scenes of the default recipes at 320x256, 16 spp,
# denoised, into out/gallery/, then small PNGs (rgb, and rgb | without barrier | depth strips) into docs/gallery/.
gallery: setup
	$(BIN)/python tools/gallery.py --out out/gallery --docs docs/gallery

clean:
	rm -rf out bench-out bench .pytest_cache build *.egg-info
	find . -name __pycache__ -type d -prune -exec rm -rf {} +

distclean: clean
	rm -rf $(VENV)
