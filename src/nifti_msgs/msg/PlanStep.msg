# One action of a plan, with flexible time bounds (s, relative to the plan start).
uint8 PENDING=0
uint8 RUNNING=1
uint8 SUCCEEDED=2
uint8 FAILED=3
uint8 CANCELLED=4

uint32 index
string action            # e.g. goto_node
string[] arguments
float64 earliest_start
float64 latest_end       # inf when unbounded
uint8 status             # one of the constants above
string reason            # why it failed or was cancelled; empty otherwise
