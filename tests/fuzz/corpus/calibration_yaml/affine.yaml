# skillsynth calibrate: [g 1] = [h 1] M (row vectors, mm), fitted from pairs16.csv
model: affine
m:
  - [0, -1.01, 0, 0]
  - [0.97999999999999998, 0, 0, 0]
  - [0, 0, 1, 0]
  - [101.5, 3.25, 12, 1]
scale: 1
points: 16
rms_mm: 2.1e-14
max_mm: 5.3e-14
condition_h: 7.41
residuals_mm: [1e-14, 2e-14, 1e-14, 3e-14, 1e-14, 2e-14, 1e-14, 3e-14, 1e-14, 2e-14, 1e-14, 3e-14, 1e-14, 2e-14, 1e-14, 5.3e-14]
