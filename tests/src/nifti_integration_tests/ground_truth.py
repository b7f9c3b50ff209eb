"""Ground-truth isolation: only evaluation tools may read the simulator's /ground_truth/* topics."""

GROUND_TRUTH_PREFIX = "/ground_truth/"
# Nodes allowed to subscribe: rviz (viewing), anything under /evaluation/, and rostest's own checkers.
DEFAULT_ALLOWED = ("/rviz", "/evaluation/", "/ground_truth_check")


def ground_truth_violations(subscriptions, allowed=DEFAULT_ALLOWED):
    """subscriptions: [(topic, [node, ...]), ...] as in the master's getSystemState. Returns sorted
    (topic, node) pairs where a node outside `allowed` (exact names or prefixes ending in '/', or names
    starting with an entry such as anonymous rviz_12345) subscribes to a ground-truth topic."""
    bad = []
    for topic, nodes in subscriptions:
        if not topic.startswith(GROUND_TRUTH_PREFIX):
            continue
        for node in nodes:
            if not any(node.startswith(a) for a in allowed):
                bad.append((topic, node))
    return sorted(bad)
