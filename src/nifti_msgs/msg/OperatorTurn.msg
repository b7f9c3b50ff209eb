# What the operator said or typed, with optional pointing.
uint8 SOURCE_TEXT=0
uint8 SOURCE_SPEECH=1

Header header
string text
uint8 source                        # SOURCE_TEXT or SOURCE_SPEECH
bool has_point                      # true when point holds a clicked waypoint ("here")
geometry_msgs/PointStamped point
string selected_object_id           # object selected in the user interface; empty for none
