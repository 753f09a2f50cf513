// The Strata scene-graph viewer: draws the view JSON that the page embeds (io/src/scene_graph_viewer.cpp writes
// it; schema in docs/viewer.md) with three.js. World frame: z up, metres. Every colour is flat (unlit materials,
// no antialiasing), so a screenshot shows exactly the colours the page lists in data-colours.
(function () {
  'use strict';

  const view = JSON.parse(document.getElementById('strata-view').textContent);
  const body = document.body;

  const COLOURS = {
    background: 0xffffff, floor: 0xe6e6e6, floorEdge: 0x8c8c8c, wall: 0x9aa4b1, keyframe: 0xd62728,
    trajectory: 0xd62728, loop: 0xe377c2, hierarchy: 0x555555, floorNode: 0x1f3a93, buildingNode: 0x111111,
    truth: 0x00a651, highlight: 0xffd400,
  };
  // Rooms: one of these by their order in the map (Tableau 10, without red and pink: those mark keyframes, loops).
  const ROOM_PALETTE = [0x4e79a7, 0xf28e2b, 0x59a14f, 0xedc948, 0xb07aa1, 0x76b7b2, 0x9c755f, 0xbab0ac];
  // Objects: by class, stable across maps (the class name hashed into the palette).
  const OBJECT_PALETTE = [0x8c564b, 0x17becf, 0xbcbd22, 0x7f7f7f, 0x9467bd, 0x2ca02c, 0xff7f0e, 0x1f77b4,
                          0x393b79, 0x637939, 0x8c6d31, 0x843c39];
  const LAYERS = [
    ['floors', 'Floors'], ['rooms', 'Rooms'], ['walls', 'Walls'], ['objects', 'Objects'], ['labels', 'Labels'],
    ['keyframes', 'Keyframes'], ['trajectory', 'Trajectory'], ['loops', 'Loop closures'],
    ['hierarchy', 'Hierarchy'], ['truth', 'Ground truth'],
  ];

  function hex(c) { return '#' + c.toString(16).padStart(6, '0'); }
  function classColour(name) {
    let h = 0;
    for (let i = 0; i < name.length; ++i) h = (h * 31 + name.charCodeAt(i)) >>> 0;
    return OBJECT_PALETTE[h % OBJECT_PALETTE.length];
  }
  function roomColour(i) { return ROOM_PALETTE[i % ROOM_PALETTE.length]; }
  // One material per colour, shared by every mesh (and line) of it: a map of hundreds of objects draws fast.
  const materials = {}, lineMaterials = {};
  function basic(colour) {
    return materials[colour] || (materials[colour] = new THREE.MeshBasicMaterial({ color: colour,
                                                                                   side: THREE.DoubleSide }));
  }
  function lineMaterial(colour) {
    return lineMaterials[colour] || (lineMaterials[colour] = new THREE.LineBasicMaterial({ color: colour }));
  }
  // Walls are see-through, so that the rooms and objects they stand around show from any side.
  const WALL_OPACITY = 0.4;
  const wallMaterial = new THREE.MeshBasicMaterial({ color: COLOURS.wall, side: THREE.DoubleSide, transparent: true,
                                                     opacity: WALL_OPACITY, depthWrite: false });
  // A colour as it shows drawn with this opacity over the background.
  function over(colour, opacity, background) {
    let out = 0;
    for (const shift of [16, 8, 0]) {
      const c = (colour >> shift) & 255, b = (background >> shift) & 255;
      out |= Math.round(opacity * c + (1 - opacity) * b) << shift;
    }
    return out;
  }
  const unitBox = new THREE.BoxBufferGeometry(1, 1, 1), unitBoxEdges = new THREE.EdgesGeometry(unitBox);

  // The floor a height belongs to in the map's ranks: the highest floor at or below it (with half a metre's slack).
  function rankAt(z) {
    let rank = 0;
    for (const f of view.floors) if (z >= f.elevation - 0.5) rank = f.rank;
    return rank;
  }

  const state = { gap: 6, visible: {}, pickables: [], selected: null, counts: {} };
  LAYERS.forEach(([id]) => { state.visible[id] = !(id === 'truth' || id === 'labels' && view.objects.length > 150); });

  let renderer;
  try {
    renderer = new THREE.WebGLRenderer({ canvas: document.getElementById('view'), antialias: false,
                                         preserveDrawingBuffer: true });
  } catch (e) {
    document.getElementById('error').textContent = 'This browser cannot draw WebGL: ' + e.message;
    body.dataset.error = 'webgl';
    return;
  }
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setClearColor(COLOURS.background);
  const scene = new THREE.Scene();
  const camera = new THREE.PerspectiveCamera(45, 1, 0.05, 5000);
  camera.up.set(0, 0, 1);
  const controls = new THREE.OrbitControls(camera, renderer.domElement);
  const layers = {};

  function lift(rank) { return rank * state.gap; }

  function polygonMesh(points, z, colour) {
    const shape = new THREE.Shape(points.map(p => new THREE.Vector2(p[0], p[1])));
    const mesh = new THREE.Mesh(new THREE.ShapeBufferGeometry(shape), basic(colour));
    mesh.position.z = z;
    return mesh;
  }
  function loopLine(points, z, colour) {
    const g = new THREE.BufferGeometry().setFromPoints(points.map(p => new THREE.Vector3(p[0], p[1], z)));
    return new THREE.LineLoop(g, lineMaterial(colour));
  }
  function segments(pairs, colour) {
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.Float32BufferAttribute(pairs.flat(), 3));
    return new THREE.LineSegments(g, lineMaterial(colour));
  }
  function label(text, position, colour) {
    const canvas = document.createElement('canvas');
    const ctx = canvas.getContext('2d');
    ctx.font = '28px sans-serif';
    canvas.width = Math.ceil(ctx.measureText(text).width) + 12;
    canvas.height = 36;
    ctx.font = '28px sans-serif';
    ctx.fillStyle = 'rgba(255,255,255,0.85)';
    ctx.fillRect(0, 0, canvas.width, canvas.height);
    ctx.fillStyle = hex(colour);
    ctx.fillText(text, 6, 28);
    const sprite = new THREE.Sprite(new THREE.SpriteMaterial({ map: new THREE.CanvasTexture(canvas),
                                                                depthTest: false }));
    sprite.scale.set(0.008 * canvas.width, 0.008 * canvas.height, 1);
    sprite.position.copy(position);
    return sprite;
  }
  function pickable(object, kind, record, extra) {
    object.userData = Object.assign({ kind: kind, record: record }, extra || {});
    state.pickables.push(object);
    return object;
  }

  const ball = new THREE.SphereBufferGeometry(0.25, 12, 8);

  // Where the hierarchy draws each node (the keys of view.hierarchy), filled while the layers are built.
  let anchors = {};

  // The convex hull of points [x, y], counter-clockwise (Andrew's monotone chain).
  function convexHull(points) {
    const p = points.slice().sort((a, b) => a[0] - b[0] || a[1] - b[1]);
    if (p.length < 3) return p;
    const cross = (o, a, b) => (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
    const half = list => {
      const out = [];
      for (const q of list) {
        while (out.length >= 2 && cross(out[out.length - 2], out[out.length - 1], q) <= 0) out.pop();
        out.push(q);
      }
      out.pop();
      return out;
    };
    return half(p).concat(half(p.slice().reverse()));
  }

  // A floor as a slab under the hull of its rooms (half a metre wider), or a small square where it has none.
  function buildFloors(group) {
    for (const f of view.floors) {
      const mine = view.rooms.filter(r => r.floor === f.rank);
      const points = [];
      for (const r of mine) for (const p of r.footprint) points.push(p);
      let outline = convexHull(points);
      if (outline.length < 3) {
        const [x, y] = f.center;
        outline = [[x - 1, y - 1], [x + 1, y - 1], [x + 1, y + 1], [x - 1, y + 1]];
      }
      const cx = outline.reduce((a, p) => a + p[0], 0) / outline.length;
      const cy = outline.reduce((a, p) => a + p[1], 0) / outline.length;
      outline = outline.map(([x, y]) => {
        const d = Math.hypot(x - cx, y - cy) || 1;
        return [x + 0.5 * (x - cx) / d, y + 0.5 * (y - cy) / d];
      });
      const z = f.elevation - 0.02 + lift(f.rank);
      group.add(pickable(polygonMesh(outline, z, COLOURS.floor), 'floor', f));
      group.add(loopLine(outline, z, COLOURS.floorEdge));
      const top = Math.max(f.elevation + 3, ...mine.map(r => r.z + r.height));
      anchors[f.key] = new THREE.Vector3(cx, cy, top + 2.5 + lift(f.rank));
    }
    return view.floors.length;
  }

  function buildRooms(group, labels) {
    view.rooms.forEach((r, i) => {
      const z = r.z + lift(r.floor);
      group.add(pickable(polygonMesh(r.footprint, z, roomColour(i)), 'room', r, { colour: roomColour(i) }));
      const top = new THREE.Vector3(r.center[0], r.center[1], z + Math.max(r.height, 2) + 1.0);
      anchors[r.key] = top;
      if (labels) labels.add(label(r.key + ' ' + r.kind, top.clone().add(new THREE.Vector3(0, 0, 0.4)), 0x333333));
    });
    return view.rooms.length;
  }

  function buildWalls(group) {
    for (const w of view.walls) {
      const a = w.from, b = w.to, dz = lift(w.floor);
      const g = new THREE.BufferGeometry();
      g.setAttribute('position', new THREE.Float32BufferAttribute([
        a[0], a[1], a[2] + dz, b[0], b[1], a[2] + dz, b[0], b[1], b[2] + dz,
        a[0], a[1], a[2] + dz, b[0], b[1], b[2] + dz, a[0], a[1], b[2] + dz], 3));
      group.add(pickable(new THREE.Mesh(g, wallMaterial), 'wall', w));
    }
    return view.walls.length;
  }

  function buildObjects(group, labels) {
    for (const o of view.objects) {
      const size = o.size.map(s => Math.max(s, 0.05));
      const mesh = new THREE.Mesh(unitBox, basic(classColour(o.class)));
      mesh.scale.set(size[0], size[1], size[2]);
      mesh.position.set(o.center[0], o.center[1], o.center[2] + lift(o.floor));
      group.add(pickable(mesh, 'object', o));
      anchors[o.key] = mesh.position.clone();
      if (labels) {
        labels.add(label(o.class, mesh.position.clone().add(new THREE.Vector3(0, 0, 0.5 * size[2] + 0.3)),
                         classColour(o.class)));
      }
    }
    return view.objects.length;
  }

  function keyframePoint(k) {
    return new THREE.Vector3(k.position[0], k.position[1], k.position[2] + lift(k.floor));
  }

  function buildKeyframes(group, trajectory) {
    const points = view.keyframes.map(keyframePoint);
    const geometry = new THREE.BufferGeometry().setFromPoints(points);
    const dots = new THREE.Points(geometry, new THREE.PointsMaterial({ color: COLOURS.keyframe, size: 5,
                                                                        sizeAttenuation: false }));
    group.add(pickable(dots, 'keyframe', null));
    if (points.length > 1) {
      trajectory.add(new THREE.Line(new THREE.BufferGeometry().setFromPoints(points),
                                    lineMaterial(COLOURS.trajectory)));
    }
    return view.keyframes.length;
  }

  function buildLoops(group) {
    const at = {};
    view.keyframes.forEach(k => { at[k.key] = keyframePoint(k); });
    const pairs = [];
    for (const [a, b] of view.loops) if (at[a] && at[b]) pairs.push([at[a].x, at[a].y, at[a].z, at[b].x, at[b].y, at[b].z]);
    if (pairs.length) group.add(segments(pairs, COLOURS.loop));
    return pairs.length;
  }

  function buildHierarchy(group) {
    const floors = view.floors.map(f => anchors[f.key]).filter(Boolean);
    if (view.buildings.length && floors.length) {
      const top = floors.reduce((m, p) => Math.max(m, p.z), -Infinity);
      const c = floors.reduce((s, p) => s.add(p), new THREE.Vector3()).multiplyScalar(1 / floors.length);
      view.buildings.forEach(b => { anchors[b] = new THREE.Vector3(c.x, c.y, top + 4); });
    }
    const pairs = [];
    for (const [parent, child] of view.hierarchy) {
      const a = anchors[parent], b = anchors[child];
      if (a && b) pairs.push([a.x, a.y, a.z, b.x, b.y, b.z]);
    }
    if (pairs.length) group.add(segments(pairs, COLOURS.hierarchy));
    const records = {};
    view.floors.forEach(f => { records[f.key] = ['floor', f, COLOURS.floorNode]; });
    view.rooms.forEach((r, i) => { records[r.key] = ['room', r, roomColour(i)]; });
    view.buildings.forEach(b => { records[b] = ['building', { key: b, floors: view.floors.length }, COLOURS.buildingNode]; });
    for (const key of Object.keys(records)) {
      if (!anchors[key]) continue;
      const [kind, record, colour] = records[key];
      const node = new THREE.Mesh(ball, basic(colour));
      node.position.copy(anchors[key]);
      group.add(pickable(node, kind, record));
    }
    return pairs.length;
  }

  function buildTruth(group) {
    const truth = view.truth;
    if (!truth) return [0, 0];
    for (const r of truth.rooms) group.add(loopLine(r.footprint, r.z + 0.03 + lift(rankAt(r.z)), COLOURS.truth));
    for (const o of truth.objects) {
      const box = new THREE.LineSegments(unitBoxEdges, lineMaterial(COLOURS.truth));
      box.scale.set(...o.size.map(v => Math.max(v, 0.01)));
      box.position.set(o.center[0], o.center[1], o.center[2] + lift(rankAt(o.center[2] - 0.5 * o.size[2])));
      box.rotation.z = o.yaw;
      group.add(box);
    }
    if (truth.trajectory.length > 1) {
      const points = truth.trajectory.map(p => new THREE.Vector3(p[0], p[1], p[2] + lift(rankAt(p[2] - 1.5))));
      group.add(new THREE.Line(new THREE.BufferGeometry().setFromPoints(points), lineMaterial(COLOURS.truth)));
    }
    return [truth.rooms.length, truth.objects.length];
  }

  // Frees what a layer made for itself (the shared materials and unit boxes stay).
  function dispose(object) {
    object.traverse(o => {
      if (o.geometry && o.geometry !== unitBox && o.geometry !== unitBoxEdges && o.geometry !== ball) {
        o.geometry.dispose();
      }
      if (o.material && o.material.map) { o.material.map.dispose(); o.material.dispose(); }
    });
  }

  function build() {
    for (const id of Object.keys(layers)) { scene.remove(layers[id]); dispose(layers[id]); }
    state.pickables = [];
    anchors = {};
    LAYERS.forEach(([id]) => { layers[id] = new THREE.Group(); layers[id].name = id; scene.add(layers[id]); });
    const c = state.counts;
    c.floors = buildFloors(layers.floors);
    // Labels (a canvas each) only while they are shown: the switch rebuilds them.
    const labels = state.visible.labels ? layers.labels : null;
    c.rooms = buildRooms(layers.rooms, labels);
    c.walls = buildWalls(layers.walls);
    c.objects = buildObjects(layers.objects, labels);
    c.keyframes = buildKeyframes(layers.keyframes, layers.trajectory);
    c.loops = buildLoops(layers.loops);
    c.hierarchyEdges = buildHierarchy(layers.hierarchy);
    [c.truthRooms, c.truthObjects] = buildTruth(layers.truth);
    LAYERS.forEach(([id]) => { layers[id].visible = state.visible[id]; });
  }

  function frame() {
    const box = new THREE.Box3();
    for (const id of ['floors', 'rooms', 'walls', 'objects', 'keyframes', 'hierarchy']) box.expandByObject(layers[id]);
    if (box.isEmpty()) box.set(new THREE.Vector3(-5, -5, 0), new THREE.Vector3(5, 5, 3));
    const centre = box.getCenter(new THREE.Vector3()), size = box.getSize(new THREE.Vector3());
    const reach = Math.max(size.x, size.y, size.z, 4);
    controls.target.copy(centre);
    camera.position.copy(centre).add(new THREE.Vector3(-0.35 * reach, -1.1 * reach, 0.9 * reach));
    camera.far = 20 * reach;
    camera.updateProjectionMatrix();
    controls.update();
  }

  function render() { renderer.render(scene, camera); }
  function resize() {
    const w = window.innerWidth, h = window.innerHeight;
    renderer.setSize(w, h, false);
    camera.aspect = w / Math.max(h, 1);
    camera.updateProjectionMatrix();
    render();
  }

  // The attributes of what the pointer is on, as a table.
  function describe(hit) {
    const d = hit.object.userData, r = d.record;
    const rows = [];
    const fmt = v => (typeof v === 'number' ? (Number.isInteger(v) ? String(v) : v.toFixed(2)) : String(v));
    const vec = v => '(' + v.map(x => x.toFixed(2)).join(', ') + ')';
    if (d.kind === 'keyframe') {
      const k = view.keyframes[hit.index];
      rows.push(['key', k.key], ['kind', 'keyframe'], ['position', vec(k.position)], ['floor', k.floor],
                ['room', k.room || 'none']);
    } else if (d.kind === 'room') {
      rows.push(['key', r.key], ['kind', r.kind], ['floor', r.floor], ['area', fmt(r.area) + ' m\u00b2'],
                ['objects', r.objects]);
      for (const [use, p] of Object.entries(r.use)) rows.push(['P(' + use + ')', fmt(p)]);
    } else if (d.kind === 'wall') {
      rows.push(['key', r.key], ['kind', 'wall'], ['floor', r.floor], ['normal', vec(r.normal)],
                ['room', r.room || 'none']);
    } else if (d.kind === 'object') {
      rows.push(['key', r.key], ['kind', 'object'], ['class', r.class], ['centre', vec(r.center)],
                ['size', vec(r.size)], ['floor', r.floor], ['room', r.room || 'none']);
    } else if (d.kind === 'floor') {
      rows.push(['key', r.key], ['kind', 'floor'], ['rank', r.rank], ['elevation', fmt(r.elevation) + ' m'],
                ['rooms', r.rooms]);
    } else {
      rows.push(['key', r.key], ['kind', d.kind], ['floors', r.floors]);
    }
    return '<table>' + rows.map(([k, v]) => '<tr><td>' + k + '</td><td>' + String(v).replace(/</g, '&lt;') +
                                '</td></tr>').join('') + '</table>';
  }

  const raycaster = new THREE.Raycaster();
  raycaster.params.Points.threshold = 0.25;
  const pointer = new THREE.Vector2();
  function pick(event) {
    const rect = renderer.domElement.getBoundingClientRect();
    pointer.set(((event.clientX - rect.left) / rect.width) * 2 - 1, -((event.clientY - rect.top) / rect.height) * 2 + 1);
    raycaster.setFromCamera(pointer, camera);
    const visible = state.pickables.filter(o => { for (let p = o; p; p = p.parent) if (!p.visible) return false; return true; });
    const hits = raycaster.intersectObjects(visible, false);
    return hits.length ? hits[0] : null;
  }
  renderer.domElement.addEventListener('pointermove', e => {
    if (state.selected) return;
    const hit = pick(e);
    if (hit) {
      document.getElementById('info').innerHTML = describe(hit);
      body.dataset.hoverKind = hit.object.userData.kind;
      body.dataset.hoverKey = hit.object.userData.record ? hit.object.userData.record.key : '';
    }
  });
  renderer.domElement.addEventListener('click', e => {
    const hit = pick(e);
    state.selected = hit;
    if (hit) document.getElementById('info').innerHTML = describe(hit) + '<em>(click empty space to release)</em>';
  });

  function layerSwitches() {
    const box = document.getElementById('layers');
    for (const [id, name] of LAYERS) {
      if (id === 'truth' && !view.truth) continue;
      const row = document.createElement('label');
      const input = document.createElement('input');
      input.type = 'checkbox';
      input.id = 'layer-' + id;
      input.checked = state.visible[id];
      input.addEventListener('change', () => {
        state.visible[id] = input.checked;
        if (id === 'labels') build();
        layers[id].visible = input.checked;
        render();
      });
      row.appendChild(input);
      row.appendChild(document.createTextNode(' ' + name));
      box.appendChild(row);
    }
    const gap = document.getElementById('gap');
    gap.value = state.gap;
    document.getElementById('gap-value').textContent = state.gap + ' m';
    gap.addEventListener('input', () => {
      state.gap = Number(gap.value);
      document.getElementById('gap-value').textContent = state.gap + ' m';
      build();
      render();
    });
  }

  // The self-test a headless browser reads: what was drawn, per layer, and the colours to look for.
  function publish() {
    const c = state.counts;
    document.getElementById('summary').textContent =
      c.floors + ' floors, ' + c.rooms + ' rooms, ' + c.walls + ' walls, ' + c.objects + ' objects, ' +
      c.keyframes + ' keyframes, ' + c.loops + ' loop closures';
    Object.assign(body.dataset, {
      floors: c.floors, rooms: c.rooms, walls: c.walls, objects: c.objects, keyframes: c.keyframes, loops: c.loops,
      hierarchyEdges: c.hierarchyEdges, truthRooms: c.truthRooms, truthObjects: c.truthObjects,
      colours: JSON.stringify({
        rooms: view.rooms.map((r, i) => hex(roomColour(i))).filter((v, i, a) => a.indexOf(v) === i),
        walls: hex(over(COLOURS.wall, WALL_OPACITY, COLOURS.background)), wall: hex(COLOURS.wall),
        wallOpacity: WALL_OPACITY, keyframes: hex(COLOURS.keyframe),
        floors: hex(COLOURS.floor),
        objects: [...new Set(view.objects.map(o => hex(classColour(o.class))))],
      }),
    });
  }

  const started = performance.now();
  build();
  layerSwitches();
  frame();
  controls.addEventListener('change', render);
  window.addEventListener('resize', resize);
  resize();
  publish();
  // With #selftest-hover in the URL: the pointer moved over the first room's node, as a person would move it, so
  // that a headless browser can check what hovering shows (data-hover-kind, data-hover-key and the panel).
  if (location.hash === '#selftest-hover' && view.rooms.length && anchors[view.rooms[0].key]) {
    const at = anchors[view.rooms[0].key].clone().project(camera);
    const rect = renderer.domElement.getBoundingClientRect();
    renderer.domElement.dispatchEvent(new PointerEvent('pointermove', {
      clientX: rect.left + (at.x + 1) / 2 * rect.width, clientY: rect.top + (1 - at.y) / 2 * rect.height,
      bubbles: true }));
  }
  body.dataset.drawMs = Math.round(performance.now() - started);
  body.dataset.loadMs = Math.round(performance.now());  // since the page was asked for: parsing three.js too
  body.dataset.ready = 'true';
})();
