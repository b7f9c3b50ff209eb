# The plans the planner has finished (succeeded, failed or cancelled), oldest first, bounded.
Header header
Plan[] plans
