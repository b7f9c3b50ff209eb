# A task for the planner, by name with arguments, e.g.
#   goto_node ["12"], visit_node ["12", "capacity"], approach_object ["car_1", "back"],
#   go_here ["12.5", "4.0"], move ["left", "1.0"], visit_graph [], explore [].
string task
string[] arguments
