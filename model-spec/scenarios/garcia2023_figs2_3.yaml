# Paper A (Garcia et al., 2023), the motion of Figs. 2-3: the foot held on the floor, the
# shin, thigh and upper body brought to the vertical by the exponential approach law (9)
# from 82°, 80° and 78° with λ = 0.5 1/s. Coordinates not listed are held at 0.
model: garcia2023_exoskeleton
phase: stance
contact: floor
duration_s: 20
step_s: 0.001
coordinates:
  phi1: {approach: {from: 82*pi/180, to: 90*pi/180, rate: 0.5}}
  phi2: {approach: {from: 80*pi/180, to: 90*pi/180, rate: 0.5}}
  phi3: {approach: {from: 78*pi/180, to: 90*pi/180, rate: 0.5}}
# The paper's claims, printed next to the project's numbers.
claims:
  min_normal_force_n: {at_least: 0}
  required_friction_coefficient: {value: 0.005, text: "f > 0.005 (Fig. 3)"}
  required_half_foot_length_m: {value: 0.165, text: "a > 16.5 cm (Fig. 3)"}
