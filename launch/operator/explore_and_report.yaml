# The default operator script of the mission (nifti_dialogue.operator_script): the paper's human-assisted
# exploration. The operator asks for exploration, sends the robot behind the first car it reports, lets it
# go on exploring, and calls it back when it is done (no car reported by the time the robot has finished:
# the second turn is left out).
turns:
  - say: explore the area and tell me what you find
    at: 0
  - say: stop and go behind the car
    after_report: car
    skip_when_idle: true   # no car reported before the robot has finished exploring
  - say: continue exploring
    when_idle: true
  - say: go back to the start
    when_idle: true
