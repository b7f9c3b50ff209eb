# A plan generated for a task, with the status of each step.
uint8 PENDING=0
uint8 RUNNING=1
uint8 SUCCEEDED=2
uint8 FAILED=3
uint8 CANCELLED=4

Header header
uint32 plan_id
TaskRequest task
PlanStep[] steps
uint8 status             # one of the constants above
string reason
