# A squat in the four-bar knee orthosis of model-spec/models/four_bar_knee_orthosis.yaml,
# from standing: the feet flat, the ankle 8 cm above the floor, the shanks brought forward to
# 70° from the horizontal, the thighs back to 140° (a knee bent by 70°) and the trunk forward
# to 65°, which keeps the centre of mass over the feet; every angle by the exponential
# approach law at 1.5 1/s. The two links' angles are not prescribed: the loop solves them at
# every instant. What it is for: the four-bar's pin forces and the knee motor's sizing.
model: four_bar_knee_orthosis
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
