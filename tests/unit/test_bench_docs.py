"""docs/benchmarks.md's generator replaces only its own block: a hand-written section before or after it (such as
"## Integrator equality tests") survives every regeneration."""
import sys

from helpers import ROOT

sys.path.insert(0, str(ROOT / "tools"))

from bench_docs import BEGIN, END, generated, merged  # noqa: E402


def test_regeneration_keeps_hand_written_sections_and_replaces_its_own_block():
    hand = "## Integrator equality tests\n\nwritten by hand: t test, power 3 %\n"
    first = merged(None, generated({}))
    assert first.count(BEGIN) == 1 and first.count(END) == 1 and "not measured yet" in first
    edited = first.replace("# Benchmarks\n", "# Benchmarks\n\nintro by hand\n") + "\n" + hand
    again = merged(edited, f"{BEGIN}\nnew figures\n{END}")
    assert "intro by hand" in again and again.endswith(hand) and "new figures" in again
    assert "not measured yet" not in again and again.count(BEGIN) == 1
    # a page without the markers (the hand-written section alone) gets the block appended, the rest kept
    appended = merged(hand, f"{BEGIN}\nx\n{END}")
    assert appended.startswith(hand.rstrip("\n")) and appended.rstrip().endswith(END)


def _clean_section(scale: float) -> dict:
    """A minimal bench_clean.py section: both targets per arm, one render, the gains."""
    figures = {"reference_relmse": {"all": 0.001}, "clean_speedup_vs_stock": 20.0 * scale, "clamp_darkening": -0.01,
               "clean_denoised_36": {"seconds": 1.0, "relmse": {"all": 0.002, "barrier": 0.003}},
               **{f"gains_{tag}": {"clean": 20.0 * scale} for tag in ("0p01", "0p002")}}
    for arm in ("stock", "raw", "adaptive", "denoised", "clamp"):
        for tag in ("0p01", "0p002"):
            figures[f"seconds_to_relmse_{tag}_{arm}"] = 1.0
    return {"machine": {"cpu": "cpu", "cores": 2, "os": "os", "python": "3"}, "mitsuba": "3 v", "commit": "c" * 40,
            "date": "d", "how": {"scene": "s"}, "figures": figures}


def test_both_clean_scenes_get_their_own_section():
    page = generated({"clean_barrier": _clean_section(1.5), "clean": _clean_section(0.25)})
    barrier, shelf = page.index("(barrier scene"), page.index("(shelf scene")
    assert barrier < page.index("30.00x") < shelf < page.index("5.00x")
    assert "not measured yet" in page and "clean_barrier: not measured" not in page


def test_roulette_section_has_a_row_per_depth_and_scene():
    depth = lambda cpu, eff: {"cpu_seconds": cpu, "cpu_seconds_min": cpu, "cpu_seconds_max": cpu,  # noqa: E731
                              "image_mean": 0.5, "relvar": {"all": 0.1, "barrier": 0.3},
                              "efficiency_vs_first": {"all": eff, "barrier": eff}}
    sec = {"machine": {"cpu": "cpu", "cores": 2, "os": "os", "python": "3"}, "mitsuba": "3 v", "commit": "c" * 40,
           "date": "d", "how": {"spp": 16},
           "figures": {"shelf": {"resolution": [306, 256], "depths": {"8": depth(6.0, 1.0), "3": depth(4.0, 1.37)}},
                       "barrier": {"resolution": [256, 256], "depths": {"8": depth(3.0, 1.0), "3": depth(2.5, 0.9)}}}}
    page = generated({"roulette": sec})
    shelf, barrier = page.index("**shelf** (306x256)"), page.index("**barrier** (256x256)")
    assert shelf < page.index("| 3 | 4.00 (4.00-4.00) | 0.1000 | 0.3000 | 1.37x | 1.37x |") < barrier
    assert barrier < page.index("| 3 | 2.50 (2.50-2.50) | 0.1000 | 0.3000 | 0.90x | 0.90x |")


def test_a_shelf_section_with_barrier_samples_shows_their_gain_and_the_brightness_behind_the_bands():
    sec = _clean_section(1.0)
    f = sec["figures"]
    for tag in ("0p01", "0p002"):
        f[f"seconds_to_relmse_{tag}_bands"] = 0.5
        f[f"gains_{tag}"].update(bands=2.0, clean_default=40.0)
    f.update(clean_speedup_vs_stock_default=40.0, barrier_spp_factor=4, band_pixels_share=0.115,
             clean_bands_16={"seconds": 0.5, "relmse": {"all": 0.001, "barrier": 0.002},
                             "mean_vs_reference": {"all": 0.999, "barrier": 0.981}})
    f["clean_denoised_36"]["mean_vs_reference"] = {"all": 0.996, "barrier": 0.927}
    page = generated({"clean": sec})
    assert "| bands | 0.5 | 0.5 |" in page and "| barrier samples (denoised / bands) | 2.00x | 2.00x |" in page
    assert "| bands_16 | 0.50 | 0.0010 | 0.0020 | 0.981 |" in page and "| denoised_36 | 1.00 | 0.0020 | 0.0030 | 0.927 |" in page
    assert "(x4 on 11.5 % of the pixels): 40.00x" in page
    assert "| lamps |" not in page      # an arm the section did not measure gets no row
