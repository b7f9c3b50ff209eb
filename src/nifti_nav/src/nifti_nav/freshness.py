"""Whether the inputs a velocity command is computed from are recent enough to drive on."""

__all__ = ["stale_input"]


def stale_input(now, scan_stamp, pose_stamp, max_age):
    """Why a command computed now from a scan and a pose with these stamps (s, or None when there is none
    yet) must not move the robot; "" when both are younger than max_age (s)."""
    for name, stamp in (("scan", scan_stamp), ("pose", pose_stamp)):
        if stamp is None:
            return "no %s yet" % name
        age = now - stamp
        if age > max_age:
            return "the %s is %.2f s old (more than ~max_input_age %.2f s)" % (name, age, max_age)
    return ""
