#!/usr/bin/env python3
"""Kummerle relative-pose error of an estimated trajectory against a relations file.

    relation_error.py TRAJECTORY RELATIONS [--json PATH]

TRAJECTORY: 'stamp x y yaw' lines (as carmen_slam writes); RELATIONS: 't_from t_to x y z roll pitch yaw'.
"""
import argparse
import json
import sys

from nifti_slam.metrics import load_relations, load_trajectory, relation_error_summary


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("trajectory")
    parser.add_argument("relations")
    parser.add_argument("--json")
    args = parser.parse_args()
    try:
        summary = relation_error_summary(load_trajectory(args.trajectory), load_relations(args.relations))
    except (OSError, ValueError, KeyError) as exc:
        print("relation_error: %s" % exc, file=sys.stderr)
        return 1
    print("translational %.4f +- %.4f m, rotational %.3f +- %.3f deg over %d relations" % (
        summary["trans_err_mean_m"], summary["trans_err_std_m"], summary["rot_err_mean_deg"],
        summary["rot_err_std_deg"], summary["relations"]))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(summary, f, indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
