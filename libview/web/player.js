// motion-view's player: plays the takes embedded in #strider-data with three.js, which is embedded
// (gzip, base64) in #strider-sources and loaded from Blob URLs (a file:// page cannot import files).
//
// Time runs on one clock for all takes; the scrub slider steps by the smallest frame time among
// them, and each take shows the frame floor(t / its frame time), its last frame once it ended
// (clock_frame_time: a rounded frame time such as 0.0333333 is taken as its rate, 1/30 s).
// Positions are metres, Y up, as written by the generator (our forward kinematics).
//
// Test hook: with "#test" in the address the player starts paused, applies the hash's
// parameters, and writes what it shows as JSON into the element #strider-test (and console.log
// "strider-test: JSON") and window.striderTest. Parameters (all optional, in this order):
//   hide=1,2       hide these takes (through their legend check boxes)
//   take=K         the take whose frame numbers `frames` gives (default 0)
//   frames=0,37    scrub to each of these frames of take K in turn (through the slider)
//   keys=ArrowRight,ArrowLeft   then press these keys
//   pick=K:NODE    then move the pointer over node NODE of take K (hover picking)
//   play=MS&speed=S&loop=0|1  then play for MS milliseconds at speed S (loop on or off) and
//                  pause (one more state)

const data = JSON.parse(document.getElementById('strider-data').textContent);
const sources = JSON.parse(document.getElementById('strider-sources').textContent);
const message = document.getElementById('message');

function moduleUrl(text) {
  return URL.createObjectURL(new Blob([text], { type: 'text/javascript' }));
}

// The embedded modules are gzip-compressed and base64-encoded (the generator's strider_embed).
async function inflate(b64) {
  if (!b64) return '';
  const bin = atob(b64);
  const bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
  const stream = new Blob([bytes]).stream().pipeThrough(new DecompressionStream('gzip'));
  return new Response(stream).text();
}

// three.module.js imports './three.core.js' (three r171 on) and OrbitControls imports 'three':
// both specifiers are pointed at the Blob URLs of the embedded modules.
async function loadThree() {
  const [core, module, orbit] = await Promise.all([sources.core, sources.module, sources.orbit].map(inflate));
  const threeUrl = moduleUrl(core ? module.split("'./three.core.js'").join(JSON.stringify(moduleUrl(core))) : module);
  const THREE = await import(threeUrl);
  const { OrbitControls } = await import(moduleUrl(orbit.replace(/from\s*(['"])three\1/g, 'from ' + JSON.stringify(threeUrl))));
  return { THREE, OrbitControls };
}

function decodeFloat32(b64) {
  const bin = atob(b64);
  const bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
  return new Float32Array(bytes.buffer);
}

const COLORS = { contact: 0xe0413a, path: 0x4a90ff, background: 0x1e1f24, grid: 0x62636b, gridMinor: 0x3a3b42 };

function start(THREE, OrbitControls) {
  const view = document.getElementById('view');
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  view.insertBefore(renderer.domElement, view.firstChild);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(COLORS.background);
  const camera = new THREE.PerspectiveCamera(40, 1, 0.02, 500);
  const controls = new OrbitControls(camera, renderer.domElement);
  controls.enableDamping = false;

  // The takes: decoded positions and one group of meshes each.
  const takes = data.takes.map((t) => ({ ...t, pos: decodeFloat32(t.positions), pathPos: decodeFloat32(t.path) }));
  const tallest = Math.max(0.5, ...takes.map((t) => t.height_m || 1.7));
  const jointGeometry = new THREE.SphereGeometry(0.022 * tallest / 1.7, 16, 12);
  const endGeometry = new THREE.SphereGeometry(0.014 * tallest / 1.7, 12, 8);
  const contactGeometry = new THREE.SphereGeometry(0.034 * tallest / 1.7, 16, 12);
  const boneGeometry = new THREE.CylinderGeometry(1, 1, 1, 8, 1);
  const contactMaterial = new THREE.MeshBasicMaterial({ color: COLORS.contact });
  const pickable = [];
  let lo = new THREE.Vector3(Infinity, 0, Infinity), hi = new THREE.Vector3(-Infinity, 0, -Infinity);

  for (const [k, t] of takes.entries()) {
    t.index = k;
    t.group = new THREE.Group();
    t.visible = true;
    const material = new THREE.MeshBasicMaterial({ color: new THREE.Color(t.color) });
    t.jointMeshes = [];
    for (let n = 0; n < t.nodes; ++n) {
      const mesh = new THREE.Mesh(t.end_site[n] ? endGeometry : jointGeometry, material);
      mesh.userData = { take: k, node: n };
      t.group.add(mesh);
      t.jointMeshes.push(mesh);
      pickable.push(mesh);
    }
    // A node that is in no bone (a static ROOT under moving hips) is not drawn, unless no node is.
    const inBone = t.parents.map((p, n) => p >= 0 && t.bone[n] === 1);
    t.parents.forEach((p, n) => { if (p >= 0 && t.bone[n] === 1) inBone[p] = true; });
    if (inBone.some((b) => b)) t.jointMeshes.forEach((m, n) => { m.visible = inBone[n]; });
    t.bones = [];
    const boneRadius = 0.009 * tallest / 1.7;
    for (let n = 0; n < t.nodes; ++n) {
      if (t.parents[n] < 0 || !t.bone[n]) continue;
      const mesh = new THREE.Mesh(boneGeometry, material);
      mesh.userData.radius = boneRadius;
      t.group.add(mesh);
      t.bones.push({ node: n, mesh });
    }
    t.contacts = t.feet.map(() => {
      const mesh = new THREE.Mesh(contactGeometry, contactMaterial);
      mesh.visible = false;
      t.group.add(mesh);
      return mesh;
    });
    const pathGeometry = new THREE.BufferGeometry();
    const lifted = Float32Array.from(t.pathPos, (v, i) => (i % 3 === 1 ? 0.003 : v));
    pathGeometry.setAttribute('position', new THREE.BufferAttribute(lifted, 3));
    t.group.add(new THREE.Line(pathGeometry, new THREE.LineBasicMaterial({ color: COLORS.path })));
    for (let f = 0; f < t.frames; ++f) {
      lo.x = Math.min(lo.x, t.pathPos[3 * f]); lo.z = Math.min(lo.z, t.pathPos[3 * f + 2]);
      hi.x = Math.max(hi.x, t.pathPos[3 * f]); hi.z = Math.max(hi.z, t.pathPos[3 * f + 2]);
    }
    scene.add(t.group);
  }

  // The ground grid: 0.5 m cells around every path, with 2 m margins, lines every metre
  // brighter. Drawn as one segment per cell edge: some software renderers drop a whole line
  // that passes behind the camera.
  const half = Math.ceil(Math.max(hi.x - lo.x, hi.z - lo.z) / 2 + 2);
  const cx = Math.round((lo.x + hi.x) / 2), cz = Math.round((lo.z + hi.z) / 2);
  const gridPoints = [], gridColors = [];
  const minor = new THREE.Color(COLORS.gridMinor), major = new THREE.Color(COLORS.grid);
  for (let i = -2 * half; i <= 2 * half; ++i) {
    const c = i % 2 === 0 ? major : minor;
    for (let j = -2 * half; j < 2 * half; ++j) {
      gridPoints.push(cx + i / 2, 0, cz + j / 2, cx + i / 2, 0, cz + (j + 1) / 2);
      gridPoints.push(cx + j / 2, 0, cz + i / 2, cx + (j + 1) / 2, 0, cz + i / 2);
      for (let v = 0; v < 4; ++v) gridColors.push(c.r, c.g, c.b);
    }
  }
  const gridGeometry = new THREE.BufferGeometry();
  gridGeometry.setAttribute('position', new THREE.Float32BufferAttribute(gridPoints, 3));
  gridGeometry.setAttribute('color', new THREE.Float32BufferAttribute(gridColors, 3));
  scene.add(new THREE.LineSegments(gridGeometry, new THREE.LineBasicMaterial({ vertexColors: true })));

  // The clock.
  const minFrameTime = Math.min(...takes.map((t) => t.clock_frame_time));
  const duration = Math.max(...takes.map((t) => (t.frames - 1) * t.clock_frame_time));
  const steps = Math.max(0, Math.round(duration / minFrameTime));
  const ui = {
    play: document.getElementById('play'), scrub: document.getElementById('scrub'),
    clock: document.getElementById('clock'), speed: document.getElementById('speed'),
    loop: document.getElementById('loop'), follow: document.getElementById('follow'),
    legend: document.getElementById('legend'), tooltip: document.getElementById('tooltip'),
  };
  ui.scrub.max = String(steps);
  const state = { time: 0, playing: false, shown: takes.map(() => 0), hovered: null };
  const frameOf = (t, time) => Math.min(t.frames - 1, Math.max(0, Math.floor(time / t.clock_frame_time + 1e-6)));
  const at = (t, f, n) => new THREE.Vector3(t.pos[3 * (f * t.nodes + n)], t.pos[3 * (f * t.nodes + n) + 1], t.pos[3 * (f * t.nodes + n) + 2]);

  const up = new THREE.Vector3(0, 1, 0);
  function pose(t, f) {
    for (let n = 0; n < t.nodes; ++n) t.jointMeshes[n].position.copy(at(t, f, n));
    for (const { node, mesh } of t.bones) {
      const a = at(t, f, t.parents[node]), b = at(t, f, node);
      const d = b.clone().sub(a);
      const len = d.length();
      mesh.visible = len > 1e-6;
      if (!mesh.visible) continue;
      mesh.position.copy(a).add(b).multiplyScalar(0.5);
      mesh.quaternion.setFromUnitVectors(up, d.divideScalar(len));
      mesh.scale.set(mesh.userData.radius, len, mesh.userData.radius);
    }
    t.feet.forEach((node, i) => {
      t.contacts[i].visible = t.planted[f * t.feet.length + i] === '1';
      t.contacts[i].position.copy(at(t, f, node));
    });
  }

  // The point the camera follows: the middle of the visible takes' path nodes, at mid height;
  // `reach` is how far from it (m, horizontally) the figures stand.
  function focus() {
    const points = [];
    takes.forEach((t, k) => { if (t.visible) points.push(at(t, state.shown[k], t.path_node).setY(0)); });
    if (points.length === 0) return null;
    const box = new THREE.Box3().setFromPoints(points);
    const centre = box.getCenter(new THREE.Vector3()).setY(0.5 * tallest);
    centre.reach = 0.5 * box.getSize(new THREE.Vector3()).length() + 0.3 * tallest;
    return centre;
  }

  // Moves the camera with the figures, and back along its view when they would not fit.
  function follow(target) {
    camera.position.add(target.clone().sub(controls.target));
    controls.target.copy(target);
    const tanHalf = Math.tan(THREE.MathUtils.degToRad(camera.fov / 2));
    const needed = Math.max(target.reach / (tanHalf * camera.aspect), (0.7 * tallest) / tanHalf);
    const offset = camera.position.clone().sub(target);
    if (offset.length() < needed) camera.position.copy(target).add(offset.setLength(needed));
    controls.update();
  }

  function show(time) {
    state.time = Math.min(Math.max(time, 0), duration);
    takes.forEach((t, k) => { state.shown[k] = frameOf(t, state.time); pose(t, state.shown[k]); });
    ui.scrub.value = String(Math.round(state.time / minFrameTime));
    const frames = takes.length === 1 ? `frame ${state.shown[0]} / ${takes[0].frames - 1}` : 'frames ' + state.shown.join(', ');
    ui.clock.textContent = `${state.time.toFixed(2)} s  ${frames}`;
    if (ui.follow.checked) {
      const target = focus();
      if (target) follow(target);
    }
    if (state.hovered) describe(state.hovered);
  }

  function render() {
    renderer.render(scene, camera);
  }

  function resize() {
    const w = Math.max(1, view.clientWidth), h = Math.max(1, view.clientHeight);
    renderer.setSize(w, h, false);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
    render();
  }

  // Hover: the nearest joint under the pointer, its world position and the file's channels.
  const raycaster = new THREE.Raycaster();
  function describe(mesh) {
    const { take, node } = mesh.userData;
    const t = takes[take];
    const p = at(t, state.shown[take], node);
    const name = t.end_site[node] ? `End Site of ${t.names[t.parents[node]]}` : t.names[node];
    ui.tooltip.textContent = `${name}\n${t.label}, frame ${state.shown[take]}\n` +
      `x ${p.x.toFixed(3)}  y ${p.y.toFixed(3)}  z ${p.z.toFixed(3)} m\n` +
      `channels: ${t.channels[node] || 'none'}`;
  }
  function hover(clientX, clientY) {
    const rect = renderer.domElement.getBoundingClientRect();
    const ndc = new THREE.Vector2(((clientX - rect.left) / rect.width) * 2 - 1, -((clientY - rect.top) / rect.height) * 2 + 1);
    raycaster.setFromCamera(ndc, camera);
    const hit = raycaster.intersectObjects(pickable.filter((m) => takes[m.userData.take].visible), false)[0];
    if (state.hovered) state.hovered.scale.setScalar(1);
    state.hovered = hit ? hit.object : null;
    ui.tooltip.hidden = !hit;
    if (hit) {
      hit.object.scale.setScalar(1.6);
      describe(hit.object);
      const vr = view.getBoundingClientRect();
      ui.tooltip.style.left = `${Math.min(clientX - vr.left + 14, vr.width - 260)}px`;
      ui.tooltip.style.top = `${clientY - vr.top + 14}px`;
    }
    render();
  }
  renderer.domElement.addEventListener('pointermove', (e) => hover(e.clientX, e.clientY));
  renderer.domElement.addEventListener('pointerleave', () => {
    if (state.hovered) state.hovered.scale.setScalar(1);
    state.hovered = null;
    ui.tooltip.hidden = true;
    render();
  });

  // The legend: one show/hide check box per take, in its colour.
  takes.forEach((t, k) => {
    const label = document.createElement('label');
    const box = document.createElement('input');
    box.type = 'checkbox';
    box.checked = true;
    box.id = `take-${k}`;
    const swatch = document.createElement('span');
    swatch.className = 'swatch';
    swatch.style.background = t.color;
    const extra = t.profile ? ` (${t.profile})` : '';
    label.append(box, swatch, document.createTextNode(` ${t.label}${extra}, ${t.frames} frames at ${(1 / t.clock_frame_time).toFixed(0)} fps`));
    box.addEventListener('change', () => {
      t.visible = box.checked;
      t.group.visible = box.checked;
      label.classList.toggle('hidden', !box.checked);
      show(state.time);
      render();
    });
    ui.legend.append(label);
  });

  // Controls.
  let last = performance.now();
  function setPlaying(playing) {
    state.playing = playing;
    ui.play.innerHTML = playing ? '&#10074;&#10074;' : '&#9654;';
    last = performance.now();
  }
  ui.play.addEventListener('click', () => {
    if (!state.playing && state.time >= duration) show(0);
    setPlaying(!state.playing);
  });
  ui.scrub.addEventListener('input', () => {
    setPlaying(false);
    show(Number(ui.scrub.value) * minFrameTime);
    render();
  });
  function step(by) {
    setPlaying(false);
    show((Math.round(state.time / minFrameTime) + by) * minFrameTime);
    render();
  }
  window.addEventListener('keydown', (e) => {
    if (e.key === 'ArrowRight' || e.key === 'ArrowLeft') {
      e.preventDefault();
      step(e.key === 'ArrowRight' ? 1 : -1);
    } else if (e.key === ' ' && e.target.tagName !== 'BUTTON') {
      e.preventDefault();
      ui.play.click();
    }
  });
  ui.follow.addEventListener('change', () => { show(state.time); render(); });
  controls.addEventListener('change', render);

  // One clock, performance.now(); a step longer than 0.25 s (a hidden tab) counts as 0.25 s.
  // Frames come from requestAnimationFrame (the test hook uses 16 ms timers: headless Chromium
  // under a virtual time budget runs no animation frames).
  let schedule = (f) => requestAnimationFrame(f);
  function tick() {
    const now = performance.now();
    if (state.playing) {
      let time = state.time + (Math.min(now - last, 250) / 1000) * Number(ui.speed.value);
      if (time > duration) {
        if (ui.loop.checked && duration > 0) time %= duration;
        else { time = duration; setPlaying(false); }
      }
      show(time);
      render();
    }
    last = now;
    schedule(tick);
  }

  // The camera: from the side (looking along +X, as the filmstrips), a little above.
  const start = focus() || new THREE.Vector3(0, 0.5 * tallest, 0);
  controls.target.copy(start);
  camera.position.copy(start).add(new THREE.Vector3(-2.6 * tallest, 0.45 * tallest, 0.6 * tallest));
  controls.update();
  new ResizeObserver(resize).observe(view);
  resize();
  show(0);
  render();
  message.hidden = true;

  const params = new URLSearchParams(location.hash.slice(1));
  if (params.has('test')) runTest(params);
  else {
    setPlaying(true);
    schedule(tick);
  }

  // The test hook (see the top of this file): drives the page through its own controls and
  // reports what the scene shows, read back from the meshes.
  function snapshot() {
    scene.updateMatrixWorld(true);
    return {
      time: state.time,
      step: Number(ui.scrub.value),
      clock: ui.clock.textContent,
      shown: [...state.shown],
      takes: takes.map((t) => ({
        visible: t.group.visible,
        nodes: t.jointMeshes.map((m) => m.getWorldPosition(new THREE.Vector3()).toArray()),
        planted: t.contacts.filter((c) => c.visible).length,
      })),
    };
  }
  function runTest(p) {
    const list = (name) => (p.get(name) || '').split(',').filter((s) => s !== '');
    for (const k of list('hide')) {
      const box = document.getElementById(`take-${k}`);
      if (box) box.click();
    }
    const result = {
      three: THREE.REVISION,
      takes: takes.map((t) => ({ label: t.label, frames: t.frames, frame_time: t.frame_time, nodes: t.nodes, joints: t.joints, color: t.color, feet: t.feet.length })),
      steps, states: [], pick: null,
    };
    const k = Number(p.get('take') || 0);
    for (const f of list('frames').map(Number)) {
      ui.scrub.value = String(Math.round((f * takes[k].clock_frame_time) / minFrameTime));
      ui.scrub.dispatchEvent(new Event('input', { bubbles: true }));
      result.states.push(snapshot());
    }
    const keys = list('keys');
    for (const key of keys) window.dispatchEvent(new KeyboardEvent('keydown', { key, bubbles: true }));
    if (keys.length) result.states.push(snapshot());
    if (p.get('pick')) {
      const [take, node] = p.get('pick').split(':').map(Number);
      const v = takes[take].jointMeshes[node].getWorldPosition(new THREE.Vector3()).project(camera);
      const rect = renderer.domElement.getBoundingClientRect();
      const x = rect.left + ((v.x + 1) / 2) * rect.width, y = rect.top + ((1 - v.y) / 2) * rect.height;
      renderer.domElement.dispatchEvent(new PointerEvent('pointermove', { clientX: x, clientY: y, bubbles: true }));
      result.pick = { take, node, tooltip: ui.tooltip.hidden ? null : ui.tooltip.textContent };
    }
    const finish = () => {
      render();
      result.errors = window.striderErrors;
      window.striderTest = result;
      document.getElementById('strider-test').textContent = JSON.stringify(result);
      console.log('strider-test: ' + JSON.stringify({ errors: result.errors, states: result.states.length }));
    };
    if (!p.get('play')) return finish();
    ui.speed.value = p.get('speed') || '1';
    if (p.has('loop')) ui.loop.checked = p.get('loop') !== '0';
    result.played = { from: state.time, ms: Number(p.get('play')), speed: Number(ui.speed.value), loop: ui.loop.checked, duration };
    schedule = (f) => setTimeout(f, 16);
    ui.play.click();
    schedule(tick);
    setTimeout(() => {
      result.played.playing = state.playing;
      if (state.playing) ui.play.click();
      result.states.push(snapshot());
      finish();
    }, result.played.ms);
  }
}

loadThree()
  .then(({ THREE, OrbitControls }) => start(THREE, OrbitControls))
  .catch((e) => {
    message.textContent = 'motion-view: ' + (e && e.message ? e.message : e);
    console.error('motion-view:', e);
    const out = document.getElementById('strider-test');
    if (location.hash.includes('test')) out.textContent = JSON.stringify({ errors: window.striderErrors });
  });
