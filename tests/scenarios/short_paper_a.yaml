# Paper A's motion (model-spec/scenarios/garcia2023_figs2_3.yaml) over its first second at
# 10 ms: small enough that a test can run it hundreds of times.
model: garcia2023_exoskeleton
phase: stance
contact: floor
duration_s: 1
step_s: 0.01
coordinates:
  phi1: {approach: {from: 82*pi/180, to: 90*pi/180, rate: 0.5}}
  phi2: {approach: {from: 80*pi/180, to: 90*pi/180, rate: 0.5}}
  phi3: {approach: {from: 78*pi/180, to: 90*pi/180, rate: 0.5}}
