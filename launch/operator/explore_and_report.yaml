# The default operator script of the mission (nifti_dialogue.operator_script): the paper's human-assisted
# exploration. The operator asks for exploration, sends the robot behind the first car it reports, lets it
# go on exploring, and calls it back when it is done.
turns:
  - say: explore the area and tell me what you find
    at: 0
  - say: stop and go behind the car
    after_report: car
  - say: continue exploring
    when_idle: true
  - say: go back to the start
    when_idle: true
