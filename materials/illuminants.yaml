# Spectral power distributions of warehouse light sources, as sums of Gaussian bands
# [centre nm, full width at half maximum nm, relative peak]. The band layout follows the published shape of
# each lamp type (phosphor-converted LEDs: a narrow InGaN blue peak plus a broad YAG phosphor hump;
# tri-phosphor fluorescent: mercury lines plus narrow rare-earth phosphor lines, like CIE F11; halophosphate
# fluorescent: mercury lines on a broad band, like CIE F2). They are models, not measurements: the test suite
# prints each one's correlated colour temperature (datagen/spectra.py `cct`). datagen scales every SPD to the
# luminance the recipe asks for, so only the shape matters here.
led_cool_white:          # ~5550 K
  - [450, 22, 0.75]
  - [565, 130, 0.50]
led_neutral_white:       # ~4260 K
  - [452, 22, 0.60]
  - [575, 130, 0.62]
led_warm_white:          # ~3000 K
  - [452, 22, 0.42]
  - [595, 130, 0.78]
fluorescent_triband:     # ~4090 K, CIE F11-like
  - [405, 4, 0.10]
  - [436, 4, 0.40]
  - [450, 30, 0.08]
  - [487, 10, 0.15]
  - [545, 6, 1.0]
  - [578, 5, 0.12]
  - [611, 7, 0.75]
  - [630, 18, 0.10]
fluorescent_cool_white:  # ~4070 K, CIE F2-like
  - [405, 4, 0.40]
  - [436, 4, 0.70]
  - [546, 4, 0.65]
  - [578, 4, 0.35]
  - [460, 50, 0.30]
  - [585, 110, 0.50]
