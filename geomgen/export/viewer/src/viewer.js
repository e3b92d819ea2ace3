// geomgen report viewer: the assembly's GLB (embedded in the page) animated over one cycle.
// Bundled with three.js into ../viewer.min.js by `npm run build` (see ../README.md).
import * as THREE from "three";
import { GLTFLoader } from "three/examples/jsm/loaders/GLTFLoader.js";
import { OrbitControls } from "three/examples/jsm/controls/OrbitControls.js";

function bytesOf(base64) {
  const text = atob(base64);
  const out = new Uint8Array(text.length);
  for (let i = 0; i < text.length; i++) out[i] = text.charCodeAt(i);
  return out.buffer;
}

export function start(opts) {
  const host = document.getElementById("viewer");
  const slider = document.getElementById("phase");
  const value = document.getElementById("phase-value");
  const play = document.getElementById("play");
  const cycle = opts.cycleDeg;
  let period = opts.periodS;
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  host.appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xf4f5f7);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x667788, 2.2));
  const sun = new THREE.DirectionalLight(0xffffff, 1.6);
  sun.position.set(1, 2, 3);
  scene.add(sun);
  const camera = new THREE.PerspectiveCamera(35, 1, 0.001, 100);
  const controls = new OrbitControls(camera, renderer.domElement);
  let mixer = null, action = null, playing = false, phase = 0, last = null, dirty = true;
  controls.addEventListener("change", () => { dirty = true; });
  const parts = new Map();
  let root = null, framed = false;

  function resize() {
    const w = host.clientWidth, h = host.clientHeight;
    renderer.setSize(w, h, false);
    camera.aspect = w / Math.max(h, 1);
    camera.updateProjectionMatrix();
    dirty = true;
  }

  function setPhase(deg) {
    phase = Math.min(Math.max(deg, 0), cycle);
    slider.value = String(phase);
    value.textContent = phase.toFixed(1);
    if (mixer) {
      const t = Math.min(phase / cycle * period, period * (1 - 1e-9));
      action.time = t;
      mixer.update(0);
    }
    dirty = true;
  }

  function highlight(names) {
    for (const [name, mesh] of parts) {
      const on = names.includes(name);
      mesh.material.emissive.setHex(on ? 0x886600 : 0x000000);
    }
    dirty = true;
  }

  // each part's colour as loaded, so that paint() can be undone
  function paint(names, hex) {
    for (const [name, mesh] of parts) {
      if (mesh.userData.color === undefined) mesh.userData.color = mesh.material.color.getHex();
      mesh.material.color.setHex(names.includes(name) ? hex : mesh.userData.color);
    }
    dirty = true;
  }

  function clear() {
    if (!root) return;
    scene.remove(root);
    root.traverse((o) => {
      if (o.isMesh) { o.geometry.dispose(); o.material.dispose(); }
    });
    parts.clear();
    root = null;
    mixer = null;
    action = null;
  }

  // load a GLB (ArrayBuffer, or base64 text) in place of the one shown; the view is framed on
  // the first, and kept for the next ones
  function load(glb, done) {
    new GLTFLoader().parse(typeof glb === "string" ? bytesOf(glb) : glb, "", (gltf) => {
      clear();
      shown(gltf);
      if (done) done();
    }, (err) => { console.error("geomgen viewer: " + err); });
  }

  function shown(gltf) {
    root = gltf.scene;
    root.traverse((o) => {
      if (o.isMesh) {
        o.material = o.material.clone();
        parts.set(o.parent && o.parent.name && !o.name ? o.parent.name : o.name, o);
      }
    });
    scene.add(root);
    if (gltf.animations.length) {
      mixer = new THREE.AnimationMixer(root);
      action = mixer.clipAction(gltf.animations[0]);
      action.play();
      action.paused = true;
      period = gltf.animations[0].duration || period;     // one cycle, as the GLB was written
    }
    setPhase(phase);
    dirty = true;
    host.dataset.ready = "true";
    if (framed) return;
    framed = true;
    const box = new THREE.Box3().setFromObject(root);
    const size = box.getSize(new THREE.Vector3()).length();
    const centre = box.getCenter(new THREE.Vector3());
    controls.target.copy(centre);
    camera.position.copy(centre).add(new THREE.Vector3(0.35, 0.3, 1.0).normalize().multiplyScalar(size * 1.3));
    camera.near = size / 1000;
    camera.far = size * 20;
    camera.updateProjectionMatrix();
    controls.update();
  }
  if (opts.glb) load(opts.glb);

  slider.addEventListener("input", () => { playing = false; play.textContent = "Play"; setPhase(+slider.value); });
  play.addEventListener("click", () => {
    playing = !playing;
    play.textContent = playing ? "Pause" : "Play";
    last = null;
  });
  for (const row of document.querySelectorAll("tr[data-phase]")) {
    row.addEventListener("click", () => {
      playing = false;
      play.textContent = "Play";
      for (const r of document.querySelectorAll("tr.selected")) r.classList.remove("selected");
      row.classList.add("selected");
      setPhase(+row.dataset.phase);
      highlight([row.dataset.a, row.dataset.b]);
      host.scrollIntoView({ block: "nearest" });
    });
  }
  window.addEventListener("resize", resize);
  resize();
  renderer.setAnimationLoop((now) => {
    if (playing) {
      if (last !== null) setPhase((phase + (now - last) / 1000 / period * cycle) % cycle);
      last = now;
    }
    controls.update();
    if (dirty) {              // draw only when something changed: idle pages cost nothing
      renderer.render(scene, camera);
      dirty = false;
    }
  });
  return { setPhase, highlight, paint, load };
}
