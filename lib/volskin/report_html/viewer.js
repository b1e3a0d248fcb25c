// volskin report viewer: two shapes per frame over the same triangles, side by
// side (one camera: synchronised) or overlaid, coloured by the per-vertex
// distance between them. three.js is inlined in #vsk-three and imported from
// a blob: URL, so the page works from file:// with no server.
function moduleUrl(id, imports = {}) {
  let src = document.getElementById(id).textContent;
  for (const [from, to] of Object.entries(imports)) src = src.split("from '" + from + "'").join("from '" + to + "'");
  return URL.createObjectURL(new Blob([src], {type: 'text/javascript'}));
}
const threeUrl = moduleUrl('vsk-three');
const THREE = await import(threeUrl);
const D = JSON.parse(document.getElementById('vsk-data').textContent);

function bytes(b64) {
  const s = atob(b64), u = new Uint8Array(s.length);
  for (let i = 0; i < s.length; ++i) u[i] = s.charCodeAt(i);
  return u.buffer;
}
const tris = new Uint32Array(bytes(D.triangles));
const left = D.left.map((b) => new Float32Array(bytes(b)));
const right = D.right.map((b) => new Float32Array(bytes(b)));
const n = D.vertices;

// |right - left| per vertex and frame; the colour scale is the largest over the frames.
const dist = right.map((r, f) => {
  const l = left[f], d = new Float32Array(n);
  for (let i = 0; i < n; ++i) d[i] = Math.hypot(r[3 * i] - l[3 * i], r[3 * i + 1] - l[3 * i + 1], r[3 * i + 2] - l[3 * i + 2]);
  return d;
});
let dmax = 0;
for (const d of dist) for (const x of d) dmax = Math.max(dmax, x);
// A perceptual ramp (viridis, 5 stops).
const ramp = [[0.267, 0.005, 0.329], [0.231, 0.322, 0.545], [0.129, 0.569, 0.549], [0.369, 0.788, 0.384], [0.993, 0.906, 0.144]];
function colour(t, out, o) {
  t = Math.min(1, Math.max(0, t)) * (ramp.length - 1);
  const i = Math.min(ramp.length - 2, Math.floor(t)), f = t - i;
  for (let c = 0; c < 3; ++c) out[o + c] = ramp[i][c] * (1 - f) + ramp[i + 1][c] * f;
}

function makeMesh(wire) {
  const g = new THREE.BufferGeometry();
  g.setIndex(new THREE.BufferAttribute(tris, 1));
  g.setAttribute('position', new THREE.BufferAttribute(new Float32Array(3 * n), 3));
  g.setAttribute('color', new THREE.BufferAttribute(new Float32Array(3 * n), 3));
  const m = wire ? new THREE.MeshBasicMaterial({color: 0x888888, wireframe: true, transparent: true, opacity: 0.35})
                 : new THREE.MeshLambertMaterial({vertexColors: true, side: THREE.DoubleSide});
  return new THREE.Mesh(g, m);
}
function sceneWith(...meshes) {
  const s = new THREE.Scene();
  s.background = new THREE.Color(0xf4f4f4);
  s.add(new THREE.HemisphereLight(0xffffff, 0x666666, 2.2));
  const sun = new THREE.DirectionalLight(0xffffff, 1.2);
  sun.position.set(1, 2, 3);
  s.add(sun);
  for (const m of meshes) s.add(m);
  return s;
}
// A VAT bake: the corrected pane is the texture looked up in a vertex shader,
// as an engine plays it. three.js's EXRLoader stores the file's first scanline
// as the texture's LAST row (row 0 at the bottom), so the README's row
// r = floor(v * H) + k * R is fetched at H - 1 - r.
async function vatMesh(vat) {
  const {EXRLoader} = await import(moduleUrl('vsk-exrloader',
      {'three': threeUrl, '../libs/fflate.module.js': moduleUrl('vsk-fflate')}));
  const exr = new EXRLoader().setDataType(THREE.FloatType).parse(bytes(vat.exr));
  const tex = new THREE.DataTexture(exr.data, exr.width, exr.height, THREE.RGBAFormat, THREE.FloatType);
  tex.minFilter = tex.magFilter = THREE.NearestFilter;
  tex.needsUpdate = true;
  const g = new THREE.BufferGeometry();
  g.setIndex(new THREE.BufferAttribute(tris, 1));
  g.setAttribute('position', new THREE.BufferAttribute(new Float32Array(bytes(vat.rest)), 3));
  g.setAttribute('vat_uv', new THREE.BufferAttribute(new Float32Array(bytes(vat.uv)), 2));
  g.setAttribute('colour', new THREE.BufferAttribute(new Float32Array(3 * n), 3));
  g.boundingSphere = new THREE.Sphere(centre, radius * 4);  // the shader moves the vertices
  const m = new THREE.ShaderMaterial({
    glslVersion: THREE.GLSL3, side: THREE.DoubleSide,
    uniforms: {u_positions: {value: tex}, u_frame: {value: 0}, u_rows: {value: vat.rows_per_frame},
               u_absolute: {value: vat.absolute}},
    vertexShader: `
      uniform highp sampler2D u_positions;
      uniform int u_frame, u_rows;
      uniform bool u_absolute;
      in vec2 vat_uv;
      in vec3 colour;
      out vec3 v_colour, v_view;
      void main() {
        ivec2 size = textureSize(u_positions, 0);
        int row = int(vat_uv.y * float(size.y)) + u_frame * u_rows;   // the README's row, counted from the top
        vec3 t = texelFetch(u_positions, ivec2(int(vat_uv.x * float(size.x)), size.y - 1 - row), 0).rgb;
        vec4 mv = modelViewMatrix * vec4(u_absolute ? t : position + t, 1.0);
        v_colour = colour;
        v_view = mv.xyz;
        gl_Position = projectionMatrix * mv;
      }`,
    fragmentShader: `
      in vec3 v_colour, v_view;
      out vec4 fragColour;
      void main() {
        vec3 n = normalize(cross(dFdx(v_view), dFdy(v_view)));
        fragColour = vec4(v_colour * (0.55 + 0.45 * abs(n.z)), 1.0);
      }`});
  const mesh = new THREE.Mesh(g, m);
  mesh.frustumCulled = false;
  mesh.vat = vat;
  return mesh;
}

// A rig bake: the corrected pane is the rig itself, played by three.js (its
// skin and morph targets) at the frame times its marker (asset.extras.volskin) records.
async function rigPlayer(b64) {
  const utils = moduleUrl('vsk-geometryutils', {'three': threeUrl});
  const {GLTFLoader} = await import(moduleUrl('vsk-gltfloader',
      {'three': threeUrl, '../utils/BufferGeometryUtils.js': utils}));
  const gltf = await new GLTFLoader().parseAsync(bytes(b64), '');
  const marker = (gltf.asset.extras || {}).volskin || {clip: 0, first_frame: D.frames[0], times: D.times};
  const mixer = new THREE.AnimationMixer(gltf.scene);
  const action = gltf.animations.length ? mixer.clipAction(gltf.animations[marker.clip]) : null;
  if (action) action.setLoop(THREE.LoopOnce), action.clampWhenFinished = true;
  const meshes = [];
  gltf.scene.traverse((o) => { if (o.isMesh) meshes.push(o); });
  const total = meshes.reduce((s, m) => s + m.geometry.attributes.position.count, 0);
  for (const m of meshes) {  // coloured by |u| when its vertices are the frames' (in glTF order)
    m.material = new THREE.MeshLambertMaterial({vertexColors: total === n, color: total === n ? 0xffffff : 0xbbbbbb,
                                                side: THREE.DoubleSide});
    m.geometry.setAttribute('color', new THREE.BufferAttribute(new Float32Array(3 * m.geometry.attributes.position.count), 3));
    m.frustumCulled = false;
  }
  return {scene: gltf.scene, setFrame(f) {
    if (action) {
      action.reset().play();
      mixer.setTime(marker.times[D.frames[f] - marker.first_frame]);
    }
    let o = 0;
    for (const m of meshes) {
      const col = m.geometry.attributes.color.array, c = col.length / 3;
      if (total === n) for (let i = 0; i < c; ++i) colour(dmax > 0 ? dist[f][o + i] / dmax : 0, col, 3 * i);
      m.geometry.attributes.color.needsUpdate = true;
      o += c;
    }
  }};
}

const box = new THREE.Box3();
for (const p of left.concat(right)) {
  const b = new THREE.Box3();
  b.setFromArray(p);
  box.union(b);
}
const centre = box.getCenter(new THREE.Vector3()), radius = Math.max(1e-9, box.getSize(new THREE.Vector3()).length() / 2);
const meshL = makeMesh(D.overlay), meshR = D.vat ? await vatMesh(D.vat) : makeMesh(false);
const rig = D.rig ? await rigPlayer(D.rig) : null;
const scenes = D.overlay ? [sceneWith(meshL, meshR)] : [sceneWith(meshL), sceneWith(rig ? rig.scene : meshR)];

// The camera frames every embedded frame's bounding box (box, centre, radius above).
const up = new THREE.Vector3(0, 1, 0);
const canvas = document.getElementById('vsk-canvas');
const renderer = new THREE.WebGLRenderer({canvas, antialias: true, preserveDrawingBuffer: true});
renderer.setPixelRatio(1);
const camera = new THREE.PerspectiveCamera(35, 1, radius / 100, radius * 100);
let azimuth = 0.6, elevation = 0.25, distance = radius * 3.2;
function placeCamera() {
  const c = Math.cos(elevation);
  camera.position.set(centre.x + distance * c * Math.sin(azimuth), centre.y + distance * Math.sin(elevation),
                      centre.z + distance * c * Math.cos(azimuth));
  camera.up.copy(up);
  camera.lookAt(centre);
}

let frame = 0;
function setFrame(f) {
  frame = Math.max(0, Math.min(left.length - 1, f | 0));
  for (const [mesh, pos] of [[meshL, left[frame]], [meshR, right[frame]]]) {
    const g = mesh.geometry, d = dist[frame];
    const col = (g.attributes.color || g.attributes.colour).array;
    for (let i = 0; i < n; ++i) colour(dmax > 0 ? d[i] / dmax : 0, col, 3 * i);
    (g.attributes.color || g.attributes.colour).needsUpdate = true;
    if (mesh.vat) {  // the shader places the vertices
      mesh.material.uniforms.u_frame.value = mesh.vat.frames[frame];
      continue;
    }
    g.attributes.position.array.set(pos);
    g.attributes.position.needsUpdate = true;
    g.computeVertexNormals();
    g.computeBoundingSphere();
  }
  if (rig) rig.setFrame(frame);
  document.getElementById('vsk-frame').value = frame;
  document.getElementById('vsk-frame-label').textContent = 'frame ' + D.frames[frame] + ' (t = ' + D.times[frame].toFixed(4) + ' s)';
  render();
}
function render() {
  const w = canvas.clientWidth, h = canvas.clientHeight;
  renderer.setSize(w, h, false);
  renderer.setScissorTest(true);
  const panes = scenes.length;
  camera.aspect = w / panes / h;
  camera.updateProjectionMatrix();
  placeCamera();
  scenes.forEach((s, i) => {
    renderer.setViewport(i * w / panes, 0, w / panes, h);
    renderer.setScissor(i * w / panes, 0, w / panes, h);
    renderer.render(s, camera);
  });
}

// Mouse: drag turns, wheel zooms (both panes: one camera).
let drag = null;
canvas.addEventListener('pointerdown', (e) => { drag = [e.clientX, e.clientY]; canvas.setPointerCapture(e.pointerId); });
canvas.addEventListener('pointerup', () => { drag = null; });
canvas.addEventListener('pointermove', (e) => {
  if (!drag) return;
  azimuth -= (e.clientX - drag[0]) * 0.01;
  elevation = Math.max(-1.5, Math.min(1.5, elevation + (e.clientY - drag[1]) * 0.01));
  drag = [e.clientX, e.clientY];
  render();
});
canvas.addEventListener('wheel', (e) => { e.preventDefault(); distance *= Math.exp(e.deltaY * 0.001); render(); }, {passive: false});

const slider = document.getElementById('vsk-frame');
slider.max = left.length - 1;
slider.addEventListener('input', () => setFrame(+slider.value));
let playing = false, last = 0;
const play = document.getElementById('vsk-play');
play.hidden = left.length < 2;
slider.hidden = left.length < 2;
play.addEventListener('click', () => { playing = !playing; play.textContent = playing ? 'pause' : 'play'; last = 0; });
const span = D.times.length > 1 ? D.times[D.times.length - 1] - D.times[0] : 0;
function tick(now) {
  if (playing && span > 0) {
    if (!last) last = now;
    const t = D.times[frame] + (now - last) / 1000;
    last = now;
    let f = frame;
    while (f + 1 < D.times.length && D.times[f + 1] <= t) ++f;
    setFrame(t > D.times[D.times.length - 1] ? 0 : f);
  }
  requestAnimationFrame(tick);
}
requestAnimationFrame(tick);
addEventListener('resize', render);
document.getElementById('vsk-left').textContent = D.left_label;
document.getElementById('vsk-right').textContent = D.right_label;
document.getElementById('vsk-legend-max').textContent = dmax.toPrecision(3);
document.getElementById('vsk-legend-label').textContent = D.colour_label;
// Links to a frame (#frame-K, the worst frames) move the viewer there too.
function follow() {
  const m = /^#frame-(\d+)$/.exec(location.hash);
  const i = m ? D.frames.indexOf(+m[1]) : -1;
  if (i >= 0) setFrame(i);
}
addEventListener('hashchange', follow);

// For the tests (and a console): pixel statistics of each pane.
function paneStats(i) {
  render();
  const gl = renderer.getContext(), w = gl.drawingBufferWidth, h = gl.drawingBufferHeight, panes = scenes.length;
  const x0 = Math.floor(i * w / panes), pw = Math.floor(w / panes), px = new Uint8Array(pw * h * 4);
  gl.readPixels(x0, 0, pw, h, gl.RGBA, gl.UNSIGNED_BYTE, px);
  let sum = 0, changed = 0, hash = 0;
  const box = [pw, h, -1, -1];  // the covered pixels' bounding box: x0, y0, x1, y1
  for (let k = 0; k < px.length; k += 4) {
    const v = px[k] + px[k + 1] + px[k + 2];
    sum += v;
    if (Math.abs(px[k] - 244) + Math.abs(px[k + 1] - 244) + Math.abs(px[k + 2] - 244) > 6) {
      ++changed;
      const x = (k / 4) % pw, y = Math.floor(k / 4 / pw);
      box[0] = Math.min(box[0], x), box[1] = Math.min(box[1], y), box[2] = Math.max(box[2], x), box[3] = Math.max(box[3], y);
    }
    hash = (hash * 31 + v) % 1000000007;
  }
  return {mean: sum / (px.length / 4), covered: changed / (px.length / 4), hash, box};
}
setFrame(0);
follow();
window.volskinViewer = {setFrame, paneStats, frames: D.frames, dmax, vat: !!D.vat, rig: !!rig, ready: true};
