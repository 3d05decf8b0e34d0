# Paper B's Tables 1 and 2 (Lavrovsky & Pismennaya 2014), as printed: the gait settings of
# each row and the paper's tuned neutral angle of the ankle spring with its accuracy rho.
# h, L and rho in centimetres, T in seconds, beta0 in radians. Table 1 is printed in two
# halves side by side, where "-" repeats the value above; the rows here are read down the left
# half, then the right half, with the dashes filled in. Printed oddities are kept as printed
# and reported by `exo tune`: row 12 reads L = 60 cm after one row of L = 55 cm (a shifted L
# column, most likely), rows 14-15 repeat rows 4-5's beta0, and row 16 prints rho = -0.012.
model: lavrovsky2014_biped
stiffness_nm: -100        # c of both tables (the text: "c = -100 N*m")
swing_height_cm: 2        # delta^2 (Appendix 1)
load_parameter: m_load    # the model parameter the tables' load sets
barrier_cm: 0.25          # the text's rho "barrier"
paper_band_rad: 0.031     # ... and the band of beta0 below it about row 1 ("about 1.8 deg")
paper_no_spring_rho_cm: [0.044, 5.2]   # rho with c = 0 over the same settings
rows:
  - {table: 1, row: 1, h_cm: 86.5, L_cm: 50, T_s: 0.7, load_kg: 100, beta0_rad: -0.177, rho_cm: 0.0015}
  - {table: 1, row: 2, h_cm: 85, L_cm: 50, T_s: 0.7, load_kg: 100, beta0_rad: -0.197, rho_cm: 0.005}
  - {table: 1, row: 3, h_cm: 84, L_cm: 50, T_s: 0.7, load_kg: 100, beta0_rad: -0.207, rho_cm: 0.023}
  - {table: 1, row: 4, h_cm: 82, L_cm: 50, T_s: 0.7, load_kg: 100, beta0_rad: -0.228, rho_cm: 0.0205}
  - {table: 1, row: 5, h_cm: 80, L_cm: 50, T_s: 0.7, load_kg: 100, beta0_rad: -0.248, rho_cm: 0.02}
  - {table: 1, row: 6, h_cm: 86.5, L_cm: 40, T_s: 0.7, load_kg: 100, beta0_rad: -0.171, rho_cm: 0.0205}
  - {table: 1, row: 7, h_cm: 85, L_cm: 40, T_s: 0.7, load_kg: 100, beta0_rad: -0.189, rho_cm: 0.002}
  - {table: 1, row: 8, h_cm: 84, L_cm: 40, T_s: 0.7, load_kg: 100, beta0_rad: -0.2, rho_cm: 0.0012}
  - {table: 1, row: 9, h_cm: 82, L_cm: 40, T_s: 0.7, load_kg: 100, beta0_rad: -0.22, rho_cm: 0.004}
  - {table: 1, row: 10, h_cm: 80, L_cm: 40, T_s: 0.7, load_kg: 100, beta0_rad: -0.239, rho_cm: 0.009}
  - {table: 1, row: 11, h_cm: 86.5, L_cm: 55, T_s: 0.7, load_kg: 100, beta0_rad: -0.17, rho_cm: 0.007}
  - {table: 1, row: 12, h_cm: 85, L_cm: 60, T_s: 0.7, load_kg: 100, beta0_rad: -0.188, rho_cm: 0.0009}
  - {table: 1, row: 13, h_cm: 84, L_cm: 60, T_s: 0.7, load_kg: 100, beta0_rad: -0.204, rho_cm: 0.014}
  - {table: 1, row: 14, h_cm: 82, L_cm: 60, T_s: 0.7, load_kg: 100, beta0_rad: -0.228, rho_cm: 0.0205}
  - {table: 1, row: 15, h_cm: 80, L_cm: 60, T_s: 0.7, load_kg: 100, beta0_rad: -0.248, rho_cm: 0.009}
  - {table: 1, row: 16, h_cm: 86.5, L_cm: 50, T_s: 0.75, load_kg: 100, beta0_rad: -0.16, rho_cm: -0.012}
  - {table: 1, row: 17, h_cm: 85, L_cm: 50, T_s: 0.75, load_kg: 100, beta0_rad: -0.18, rho_cm: 0.0018}
  - {table: 1, row: 18, h_cm: 84, L_cm: 50, T_s: 0.75, load_kg: 100, beta0_rad: -0.19, rho_cm: 0.026}
  - {table: 1, row: 19, h_cm: 82, L_cm: 50, T_s: 0.75, load_kg: 100, beta0_rad: -0.21, rho_cm: 0.032}
  - {table: 1, row: 20, h_cm: 80, L_cm: 50, T_s: 0.75, load_kg: 100, beta0_rad: -0.247, rho_cm: 0.0008}
  - {table: 1, row: 21, h_cm: 86.5, L_cm: 50, T_s: 0.65, load_kg: 100, beta0_rad: -0.195, rho_cm: 0.014}
  - {table: 1, row: 22, h_cm: 85, L_cm: 50, T_s: 0.65, load_kg: 100, beta0_rad: -0.217, rho_cm: 0.0028}
  - {table: 1, row: 23, h_cm: 84, L_cm: 50, T_s: 0.65, load_kg: 100, beta0_rad: -0.229, rho_cm: 0.0005}
  - {table: 1, row: 24, h_cm: 82, L_cm: 50, T_s: 0.65, load_kg: 100, beta0_rad: -0.25, rho_cm: 0.0178}
  - {table: 1, row: 25, h_cm: 80, L_cm: 50, T_s: 0.65, load_kg: 100, beta0_rad: -0.268, rho_cm: 0.0064}
  - {table: 2, row: 1, h_cm: 86.5, L_cm: 50, T_s: 0.7, load_kg: 75, beta0_rad: -0.196, rho_cm: 0.0016}
  - {table: 2, row: 2, h_cm: 84, L_cm: 50, T_s: 0.7, load_kg: 75, beta0_rad: -0.229, rho_cm: 0.0008}
  - {table: 2, row: 3, h_cm: 82, L_cm: 50, T_s: 0.7, load_kg: 75, beta0_rad: -0.249, rho_cm: 0.0038}
  - {table: 2, row: 4, h_cm: 86.5, L_cm: 50, T_s: 0.7, load_kg: 50, beta0_rad: -0.196, rho_cm: 0.0054}
  - {table: 2, row: 5, h_cm: 84, L_cm: 50, T_s: 0.7, load_kg: 50, beta0_rad: -0.2287, rho_cm: 0.0037}
  - {table: 2, row: 6, h_cm: 82, L_cm: 50, T_s: 0.7, load_kg: 50, beta0_rad: -0.249, rho_cm: 0.0051}
