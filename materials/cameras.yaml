# Spectral sensitivities of camera sensors, for `render.camera_response`: each channel is a sum of Gaussian
# bands [centre nm, FWHM nm, relative peak], multiplied by an IR-cut filter's edge (nm) when given.
# datagen scales each channel to unit integral, so an equal-energy spectrum of radiance 1 reads (1, 1, 1):
# an equal-energy white balance. The default `cie` (not listed here) is Mitsuba's CIE 1931 -> linear sRGB.
industrial_rgb:          # a typical Bayer global-shutter CMOS (machine vision) behind a 650 nm IR-cut filter
  red:   [[605, 75, 1.0], [530, 50, 0.10], [460, 40, 0.04]]
  green: [[535, 85, 1.0], [460, 40, 0.12], [610, 50, 0.15]]
  blue:  [[465, 65, 1.0], [535, 50, 0.12]]
  ir_cut_nm: 650
