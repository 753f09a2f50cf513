"""Map a built-in building with the mapper and ask the map questions: which room is a point in, what is in each
room, how to walk from one room to another.

    PYTHONPATH=build/python python3 examples/python/map_and_query.py [SCENE] [-o MAP_DIR]
"""
import argparse

import numpy as np

import strata


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scene", nargs="?", default="small", help="small, office, tower, dynamic or SCENE.yaml")
    parser.add_argument("-o", "--output", default="", help="write the map (and its viewer page) here")
    args = parser.parse_args()

    summary, graph = strata.run(args.scene, output=args.output)
    print(f"{args.scene}: {summary['keyframes']} keyframes, ATE {summary['ate_rmse']:.3f} m, "
          f"{summary['rooms_found']} rooms, {summary['loops_found']} loops")

    for room in graph.nodes(strata.Layer.ROOM):
        node = graph.node(room)
        objects = [graph.node(o)["class_name"] for o in graph.objects_in(room)]
        use = max(node["use"], key=node["use"].get) if any(node["use"].values()) else "unknown"
        print(f"  {room} {node['room_kind']:<9} {graph.area(room):6.1f} m2  on {graph.floor_of(room)}  "
              f"used as {use:<8} holds {', '.join(objects) or 'nothing'}")

    # Where the robot ended, for each keyframe at once.
    keyframes = graph.nodes(strata.Layer.POSE)
    positions = np.array([graph.position(k) for k in keyframes])
    rooms = graph.rooms_at(positions)
    print(f"  {sum(r is not None for r in rooms)} of {len(keyframes)} keyframes are in a room")

    first, last = graph.nodes(strata.Layer.ROOM)[0], graph.nodes(strata.Layer.ROOM)[-1]
    print(f"  from {first} to {last}: {' -> '.join(str(r) for r in graph.path(first, last)) or 'no path'}")


if __name__ == "__main__":
    main()
