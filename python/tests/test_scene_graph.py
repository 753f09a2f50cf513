"""The scene graph from Python: every public query of graph/scene_graph.h, keys, loading and saving."""
import math
import os
import re

import numpy as np
import pytest

import strata

HEADER = os.path.join(os.path.dirname(__file__), "../../graph/include/strata/graph/scene_graph.h")


def snake(name):
    return re.sub(r"(?<!^)(?=[A-Z])", "_", name).lower()


def public_queries():
    """The const member functions SceneGraph declares in its public section (the queries), by name."""
    text = open(HEADER).read()
    body = text[text.index("class SceneGraph"):]
    public = body[body.index("public:"):body.index("private:")]
    names = set(re.findall(r"\b([a-z][A-Za-z0-9]*)\([^;{]*\)\s*const\b", public))
    return sorted(names - {"graph", "find", "get"})  # the factor graph and typed lookups have dicts instead


def test_every_public_query_is_bound():
    queries = public_queries()
    assert len(queries) >= 15, queries  # the parse found the queries
    missing = [q for q in queries if not hasattr(strata.SceneGraph, snake(q))]
    assert not missing, f"SceneGraph queries without a Python binding: {missing}"


def test_keys_are_their_text():
    k = strata.Key("r12")
    assert k.layer == strata.Layer.ROOM and k.index == 12 and str(k) == "r12"
    assert k == "r12" and k == strata.Key(strata.Layer.ROOM, 12)
    assert {k: 1}["r12"] == 1
    with pytest.raises(strata.InvalidArgument):
        strata.Key("not a key")


def test_queries_on_a_mapped_building(small_map):
    _, g, _ = small_map
    rooms = g.nodes(strata.Layer.ROOM)
    assert len(rooms) >= 4
    room = rooms[0]
    footprint = g.footprint(room)
    assert footprint.shape[1] == 2 and footprint.shape[0] >= 3
    # The area is the shoelace area of the footprint, counter-clockwise.
    x, y = footprint[:, 0], footprint[:, 1]
    shoelace = 0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y)
    assert shoelace > 0 and math.isclose(g.area(room), shoelace, rel_tol=1e-9)
    centre = np.append(footprint.mean(axis=0), 1.0)
    assert g.room_at(centre) == room
    assert g.rooms_at(np.array([centre, [1e4, 1e4, 0]])) == [room, None]
    assert g.floor_of(room) in g.nodes(strata.Layer.FLOOR)
    box = g.bounding_box(room)
    assert box.shape == (2, 3) and np.all(box[0] <= box[1])
    for o in g.objects_in(room):
        assert g.node(o)["layer"] == strata.Layer.OBJECT
        assert g.parent(o) == room
    chairs = g.objects_in(room, "chair")
    assert all(g.node(o)["class_name"] == "chair" for o in chairs)
    near = g.nearest(strata.Layer.OBJECT, centre, 3)
    assert 1 <= len(near) <= 3
    adjacent = g.adjacent_rooms(room)
    assert adjacent and all(r in rooms for r in adjacent)
    assert g.path(room, adjacent[0])[0] == room and g.path(room, adjacent[0])[-1] == adjacent[0]
    assert g.find_footprint(room) is not None
    node = g.node(room)
    assert node["kind"] in ("room", "corridor", "stairwell") and node["parent"] == g.floor_of(room)
    assert math.isclose(sum(node["use"].values()), 1.0, abs_tol=1e-6) or sum(node["use"].values()) == 0
    assert len(g.position("x0")) == 3
    assert g.has_node(room) and room in g and len(g) == g.node_count()
    assert all(d["a"] in rooms and d["b"] in rooms for d in g.doors)


def test_save_and_load_are_lossless(small_map, tmp_path):
    _, g, _ = small_map
    path = str(tmp_path / "copy.json")
    g.save(path)
    again = strata.load_scene_graph(path)
    assert again.to_json() == g.to_json()
    assert strata.scene_graph_from_json(g.to_json()).node_count() == g.node_count()


def test_bad_files_raise_located_errors(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "strata-scene-graph", "version": 2,\n "nodes": [oops]}\n')
    with pytest.raises(strata.ParseError, match="bad.json"):
        strata.load_scene_graph(str(bad))
    with pytest.raises(strata.IoError):
        strata.load_scene_graph(str(tmp_path / "missing.json"))
    with pytest.raises(OSError):  # IoError is an OSError too
        strata.load_scene_graph(str(tmp_path / "missing.json"))


def test_the_viewer_page(small_map, tmp_path):
    _, g, _ = small_map
    page = tmp_path / "view.html"
    g.write_viewer(str(page), "small")
    text = page.read_text()
    assert "strata-scene-view" in text and "<script src" not in text
