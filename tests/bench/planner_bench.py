#!/usr/bin/env python3
"""Plan latency of the Prolog planner through the engine bridge (MQI), against networkx.

    .venv/bin/python tests/bench/planner_bench.py [--sizes 100,500,1000,2000,5000] [--queries 20]
        [--seed 1] [--json PATH]

Graphs: n random points in a square of side 2.5 sqrt(n) m (about 6 m^2 a node, like toposeg's regions),
Delaunay-triangulated (planar and connected); edges longer than 3x the median are dropped unless that
disconnects the graph; distance = Euclidean length x U(1, 1.2), capacity = U(0.4, 3) m.
Per size, --queries random (start, target) pairs: the robot state is set to the start node (not timed),
then plan("visit_node", [target, "distance"]) is timed end to end (Python call to PlanResult); the path
length (sum of the plan's edge distances) must equal networkx's dijkstra_path_length on the same graph,
which is timed in the same run (networkx_<n>_ms: one shortest path, graph already built). Also
visit_node by capacity (widest path; its bottleneck checked against a networkx maximum spanning tree),
visit_graph on the 100-node graph, and knowledge updates of 1,000 facts (replace_graph with 400 nodes
and 600 edges; upsert_objects of 1,000 objects), each one bridge call.
Targets: visit_node on 2,000 nodes under 100 ms, updates of 1,000 facts under 50 ms.
Flat JSON keys (medians, ms): visit_node_<n>_ms, visit_node_capacity_<n>_ms, networkx_<n>_ms,
visit_node_<n>_p90_ms, visit_node_<n>_cpu_ms (CPU time of the same plan inside Prolog, without the
bridge; less sensitive to other load on the machine), replace_graph_<n>_ms, visit_graph_100_ms, visit_graph_100_tour_ratio (route length / networkx's
greedy_tsp tour on the metric closure opened at the start node; lower is better), update_1000_ms, update_objects_1000_ms, engine_start_ms, path_mismatches.
"""
import argparse
import json
import math
import random
import statistics
import sys
import time
from pathlib import Path

import networkx as nx
import numpy as np
from scipy.spatial import Delaunay

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "src" / "nifti_planner" / "src"))
from nifti_planner.engine import PrologEngine  # noqa: E402
from nifti_planner.knowledge import Edge, Node, ObjectInfo  # noqa: E402


def random_graph(n, rng):
    side = 2.5 * math.sqrt(n)
    pts = rng.uniform(0, side, size=(n, 2))
    tri = Delaunay(pts)
    pairs = set()
    for s in tri.simplices:
        for i in range(3):
            a, b = int(s[i]), int(s[(i + 1) % 3])
            pairs.add((min(a, b), max(a, b)))
    length = {p: float(np.hypot(*(pts[p[0]] - pts[p[1]]))) for p in pairs}
    g = nx.Graph()
    g.add_nodes_from(range(n))
    cut = 3 * statistics.median(length.values())
    long_edges = []
    for p in sorted(pairs):
        if length[p] > cut:
            long_edges.append(p)
        else:
            g.add_edge(*p)
    for p in sorted(long_edges, key=length.get):   # keep long edges only where they connect
        if not nx.has_path(g, *p):
            g.add_edge(*p)
    nodes = [Node(i, "region", float(pts[i, 0]), float(pts[i, 1]), float(rng.uniform(2, 12)),
                  float(rng.uniform(0.5, 1.0))) for i in range(n)]
    edges = []
    for a, b in g.edges():
        d = length[(min(a, b), max(a, b))] * float(rng.uniform(1.0, 1.2))
        c = float(rng.uniform(0.4, 3.0))
        g[a][b]["distance"] = d
        g[a][b]["capacity"] = c
        edges.append(Edge(a, b, d, c))
    assert nx.is_connected(g)
    return nodes, edges, g


def path_length(g, start, steps):
    nodes = [start] + [int(s.args[0]) for s in steps]
    return sum(g[a][b]["distance"] for a, b in zip(nodes, nodes[1:]) if a != b), nodes


def bottleneck(g, nodes):
    return min((g[a][b]["capacity"] for a, b in zip(nodes, nodes[1:]) if a != b), default=math.inf)


def ms(t0):
    return (time.perf_counter() - t0) * 1000.0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sizes", default="100,500,1000,2000,5000")
    ap.add_argument("--queries", type=int, default=20)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--json")
    a = ap.parse_args()
    rng = np.random.default_rng(a.seed)
    pick = random.Random(a.seed)
    out = {}
    mismatches = 0

    t0 = time.perf_counter()
    eng = PrologEngine(timeout_s=30.0)
    out["engine_start_ms"] = ms(t0)
    try:
        for n in [int(s) for s in a.sizes.split(",")]:
            nodes, edges, g = random_graph(n, rng)
            t0 = time.perf_counter()
            eng.replace_graph(nodes, edges)
            load = ms(t0)
            times, ctimes, nxt, cpu = [], [], [], []
            for _ in range(a.queries):
                s, t = pick.randrange(n), pick.randrange(n)
                eng.set_robot_state(nodes[s].x, nodes[s].y, 0.0, s)
                t0 = time.perf_counter()
                res = eng.plan("visit_node", [str(t), "distance"])
                times.append(ms(t0))
                if not res.ok:
                    raise SystemExit(f"visit_node {s}->{t} on {n} nodes failed: {res.reason}")
                t0 = time.perf_counter()
                ref = nx.dijkstra_path_length(g, s, t, weight="distance")
                nxt.append(ms(t0))
                got, _ = path_length(g, s, res.steps) if s != t else (0.0, None)
                if abs(got - ref) > 1e-6 * max(1.0, ref):
                    mismatches += 1
                    print(f"  mismatch {s}->{t}: prolog {got:.6f} networkx {ref:.6f}")
                # the same plan's CPU time inside Prolog (insensitive to other load on the machine)
                sol = eng.query(f"statistics(cputime, A), plan_task(visit_node({t}, distance), 0.0, [], _), "
                                f"statistics(cputime, B), Ms is (B - A) * 1000", 1)
                cpu.append(float(sol[0].rsplit("Ms = ", 1)[1]))
                t0 = time.perf_counter()
                cres = eng.plan("visit_node", [str(t), "capacity"])
                ctimes.append(ms(t0))
                if s != t and n <= 2000:
                    mst = nx.maximum_spanning_tree(g, weight="capacity")
                    ref_b = bottleneck(g, nx.shortest_path(mst, s, t))
                    got_b = bottleneck(g, path_length(g, s, cres.steps)[1])
                    if abs(got_b - ref_b) > 1e-9:
                        mismatches += 1
                        print(f"  capacity mismatch {s}->{t}: prolog {got_b} networkx {ref_b}")
            med, p90 = statistics.median(times), sorted(times)[int(0.9 * (len(times) - 1))]
            out[f"visit_node_{n}_ms"] = med
            out[f"visit_node_{n}_p90_ms"] = p90
            out[f"visit_node_capacity_{n}_ms"] = statistics.median(ctimes)
            out[f"networkx_{n}_ms"] = statistics.median(nxt)
            out[f"visit_node_{n}_cpu_ms"] = statistics.median(cpu)
            out[f"replace_graph_{n}_ms"] = load
            print(f"n={n:5d} edges={len(edges):5d}: visit_node median {med:7.2f} ms (p90 {p90:7.2f}), "
                  f"Prolog CPU {out[f'visit_node_{n}_cpu_ms']:6.2f} ms, capacity {out[f'visit_node_capacity_{n}_ms']:7.2f} ms, "
                  f"networkx {out[f'networkx_{n}_ms']:6.2f} ms, "
                  f"replace_graph {load:7.1f} ms")

        # visit_graph on 100 nodes
        nodes, edges, g = random_graph(100, rng)
        eng.replace_graph(nodes, edges)
        eng.set_robot_state(nodes[0].x, nodes[0].y, 0.0, 0)
        vt = []
        for _ in range(5):
            t0 = time.perf_counter()
            res = eng.plan("visit_graph", [])
            vt.append(ms(t0))
        if not res.ok:
            raise SystemExit(f"visit_graph failed: {res.reason}")
        route = [0] + [int(s.args[0]) for s in res.steps]
        assert set(route) == set(range(100)), "visit_graph missed regions"
        tour = sum(nx.dijkstra_path_length(g, a_, b_, weight="distance") for a_, b_ in zip(route, route[1:]))
        # reference: networkx's greedy TSP on the metric closure (a closed tour from node 0)
        closure = nx.Graph()
        dist = dict(nx.all_pairs_dijkstra_path_length(g, weight="distance"))
        for i in range(100):
            for j in range(i + 1, 100):
                closure.add_edge(i, j, weight=dist[i][j])
        ref_cycle = nx.approximation.greedy_tsp(closure, weight="weight", source=0)
        # an open route from 0: drop the longer of the cycle's two edges at node 0
        ref_len = sum(dist[x][y] for x, y in zip(ref_cycle, ref_cycle[1:]))
        ref_len -= max(dist[ref_cycle[0]][ref_cycle[1]], dist[ref_cycle[-2]][ref_cycle[-1]])
        out["visit_graph_100_ms"] = statistics.median(vt)
        out["visit_graph_100_steps"] = len(res.steps)
        out["visit_graph_100_tour_ratio"] = tour / ref_len
        print(f"visit_graph 100 nodes: median {out['visit_graph_100_ms']:.1f} ms, {len(res.steps)} steps, "
              f"route {tour:.1f} m vs {ref_len:.1f} m for networkx's greedy tour opened at the start")

        # updates of 1,000 facts in one call
        nodes, edges, _ = random_graph(400, rng)
        edges = edges[:600]
        assert len(nodes) + len(edges) == 1000
        ut = []
        for _ in range(10):
            t0 = time.perf_counter()
            eng.replace_graph(nodes, edges)
            ut.append(ms(t0))
        objs = [ObjectInfo(f"obj_{i}", "car", pick.uniform(0, 50), pick.uniform(0, 50), 0.0, "red")
                for i in range(1000)]
        ot = []
        for _ in range(10):
            t0 = time.perf_counter()
            eng.upsert_objects(objs)
            ot.append(ms(t0))
        out["update_1000_ms"] = statistics.median(ut)
        out["update_objects_1000_ms"] = statistics.median(ot)
        print(f"updates of 1,000 facts: replace_graph {out['update_1000_ms']:.1f} ms, "
              f"upsert_objects {out['update_objects_1000_ms']:.1f} ms")
    finally:
        eng.close()
    out["path_mismatches"] = mismatches
    print(f"path mismatches: {mismatches}")
    for k, target in (("visit_node_2000_ms", 100.0), ("update_1000_ms", 50.0)):
        if k in out:
            print(f"{k} = {out[k]:.1f} (target < {target:.0f}): {'ok' if out[k] < target else 'MISSED'}")
    if a.json:
        Path(a.json).write_text(json.dumps(out, indent=1, sort_keys=True))
    return 1 if mismatches else 0


if __name__ == "__main__":
    sys.exit(main())
