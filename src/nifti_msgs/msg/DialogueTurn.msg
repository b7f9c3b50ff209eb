# One turn of the operator-robot dialogue, as the dialogue history keeps it.
uint8 SPEAKER_OPERATOR=0
uint8 SPEAKER_ROBOT=1

time stamp
uint8 speaker              # SPEAKER_OPERATOR or SPEAKER_ROBOT
string text
uint8 source               # operator turns: OperatorTurn.SOURCE_TEXT or SOURCE_SPEECH
uint8 kind                 # robot turns: RobotTurn.REPORT, ANSWER, CLARIFICATION or ERROR
string interpretation      # operator turns: what the robot understood, e.g. "task approach_object car_1 back";
                           # robot reports of an object: "found car car_1" or "corrected car car_1"
