"""Optimize a g2o or TORO pose graph and, when matplotlib is there, plot it before and after.

    PYTHONPATH=build/python python3 examples/python/optimize_g2o.py GRAPH.g2o [-o OUT.g2o] [--plot PLOT.png]
"""
import argparse

import numpy as np

import strata


def positions(poses, dimension):
    ids = sorted(poses)
    return np.array([poses[i][:2] if dimension == 2 else poses[i][:2, 3] for i in ids])


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("graph", help="g2o or TORO file")
    parser.add_argument("-o", "--output", default="", help="write the optimized graph (g2o)")
    parser.add_argument("--objective", default="chi2", choices=["chi2", "sesync"])
    parser.add_argument("--robust", default="none", choices=["none", "huber", "cauchy", "dcs", "gnc"])
    parser.add_argument("--plot", default="", help="PNG of the trajectory before and after (needs matplotlib)")
    args = parser.parse_args()

    graph = strata.read_pose_graph(args.graph)
    result = strata.optimize(graph, objective=args.objective, robust=args.robust)
    print(f"{args.graph}: {len(result['poses'])} poses, {result['edges']} edges, cost {result['initial_cost']:.6g} "
          f"-> {result['final_cost']:.6g} in {result['iterations']} iterations "
          f"({result['init_seconds'] + result['solve_seconds']:.2f} s), {len(result['rejected'])} edges rejected")
    if args.output:
        strata.write_g2o(args.output, graph, result["poses"])
        print(f"wrote {args.output}")
    if args.plot:
        try:
            import matplotlib
            matplotlib.use("Agg")
            import matplotlib.pyplot as plt
        except ImportError:
            print("matplotlib is not installed (apt-get install python3-matplotlib): no plot")
            return
        before = positions(strata.optimize(graph, init="odometry", max_iterations=1)["poses"], graph.dimension)
        after = positions(result["poses"], graph.dimension)
        fig, ax = plt.subplots(figsize=(7, 7))
        ax.plot(before[:, 0], before[:, 1], lw=0.6, color="0.6", label="odometry")
        ax.plot(after[:, 0], after[:, 1], lw=0.8, color="tab:blue", label="optimized")
        ax.set_aspect("equal")
        ax.legend()
        fig.savefig(args.plot, dpi=120)
        print(f"wrote {args.plot}")


if __name__ == "__main__":
    main()
