# A squat in the cuffed exoskeleton of model-spec/models/cuffed_exoskeleton.yaml, from
# standing: the feet flat, the ankle 8 cm above the floor, the shanks brought forward to 70°
# from the horizontal, the thighs back to 140° (a knee bent by 70°) and the trunk forward to
# 65°, every angle by the exponential approach law at 1.5 1/s; the exoskeleton's segments
# follow the wearer's at the same angles (a stiffly position-controlled device). With its
# knee axis 1 cm above the wearer's, the cuffs stretch as the knee bends: what they push
# with, against their 150 N limit, and what the drives give. `--params knee_misalignment=…`
# varies the misalignment; `max_force` here would replace the cuffs' limits.
model: cuffed_exoskeleton
phase: stance
contact: floor
duration_s: 4
step_s: 0.001
coordinates:
  x_o: {held: 0}
  y_o: {held: 0.08}
  phi0: {held: 0}
  phi1: {approach: {from: pi/2, to: 70*pi/180, rate: 1.5}}
  phi2: {approach: {from: pi/2, to: 140*pi/180, rate: 1.5}}
  phi3: {approach: {from: pi/2, to: 65*pi/180, rate: 1.5}}
  phi_exo_shank: {approach: {from: pi/2, to: 70*pi/180, rate: 1.5}}
  phi_exo_thigh: {approach: {from: pi/2, to: 140*pi/180, rate: 1.5}}
