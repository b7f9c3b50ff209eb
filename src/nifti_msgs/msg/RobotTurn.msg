# What the robot says to the operator.
uint8 REPORT=0
uint8 ANSWER=1
uint8 CLARIFICATION=2
uint8 ERROR=3

Header header
string text
uint8 kind                          # one of the constants above
