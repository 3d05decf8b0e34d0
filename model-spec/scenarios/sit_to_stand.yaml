# Standing up in the exoskeleton of model-spec/models/sit_to_stand_exoskeleton.yaml, from
# the instant the seat is left: the feet flat, the ankle 8 cm above the floor, the shanks at
# 70°, the thighs at 155° (the hips behind and above the knees) and the trunk leaning forward
# at 30° from the horizontal, which puts the centre of mass over the feet; every angle brought
# to the vertical by the exponential approach law at 1.2 1/s. What it is for: the torques,
# speeds and powers the ankle, knee and hip drives must give, against the motors' limits.
model: sit_to_stand_exoskeleton
phase: stance
contact: floor
duration_s: 4
step_s: 0.001
coordinates:
  y_o: {held: 0.08}
  phi1: {approach: {from: 70*pi/180, to: pi/2, rate: 1.2}}
  phi2: {approach: {from: 155*pi/180, to: pi/2, rate: 1.2}}
  phi3: {approach: {from: 30*pi/180, to: pi/2, rate: 1.2}}
