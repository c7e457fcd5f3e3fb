// The 3D view: the observed point cloud (world frame, z up, metres), the target's points, the
// estimated pose box and the chosen grasp drawn as a two-finger gripper at T_world_tcp
// (TCP frame: z = approach, y = closing axis; core/grasp.py).
import * as THREE from "three";
import { OrbitControls } from "three/addons/controls/OrbitControls.js";

function decodePoints(b64) {
  if (!b64) return new Float32Array(0);
  const bytes = Uint8Array.from(atob(b64), (c) => c.charCodeAt(0));
  return new Float32Array(bytes.buffer);
}

function matrix4(rows) {
  const m = new THREE.Matrix4();
  m.set(...rows.flat());
  return m;
}

export class CloudView {
  constructor(element) {
    this.element = element;
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    element.appendChild(this.renderer.domElement);
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0x1b1e24);
    this.camera = new THREE.PerspectiveCamera(45, 1, 0.01, 20);
    this.camera.up.set(0, 0, 1);
    this.camera.position.set(1.35, 0.0, 0.8); // from the speaker's side, like the scene's camera
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.target.set(0.5, 0, 0.05);
    this.controls.update();
    this.controls.addEventListener("change", () => this.draw());
    const grid = new THREE.GridHelper(1.2, 12, 0x444a55, 0x30343c);
    grid.rotation.x = Math.PI / 2; grid.position.set(0.5, 0, 0);
    this.scene.add(grid, new THREE.AxesHelper(0.1));
    this.layers = new THREE.Group();
    this.scene.add(this.layers);
    new ResizeObserver(() => this.resize()).observe(element);
    this.resize();
  }

  resize() {
    const w = this.element.clientWidth || 300, h = this.element.clientHeight || 300;
    this.renderer.setSize(w, h, false);
    this.renderer.domElement.style.width = "100%"; this.renderer.domElement.style.height = "100%";
    this.camera.aspect = w / h; this.camera.updateProjectionMatrix();
    this.draw();
  }

  clear() {
    for (const child of [...this.layers.children]) {
      this.layers.remove(child);
      child.traverse((o) => { if (o.geometry) o.geometry.dispose(); if (o.material) o.material.dispose(); });
    }
  }

  show(msg) {
    this.clear();
    if (!msg) { this.draw(); return; }
    this.addPoints(decodePoints(msg.scene_points), null, 0.004);
    this.addPoints(decodePoints(msg.target_points), 0xff3b3b, 0.007);
    if (msg.box) this.addBox(msg.box);
    if (msg.grasp) this.addGrasp(msg.grasp);
    this.focus(msg);
    this.draw();
  }

  addPoints(xyz, colour, size) {
    if (!xyz.length) return;
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute("position", new THREE.BufferAttribute(xyz, 3));
    let material;
    if (colour === null) { // grey by height, so the table and what stands on it read apart
      const colours = new Float32Array(xyz.length);
      for (let i = 0; i < xyz.length; i += 3) {
        const v = Math.min(1, 0.35 + 4 * Math.max(0, xyz[i + 2]));
        colours[i] = colours[i + 1] = colours[i + 2] = v;
      }
      geometry.setAttribute("color", new THREE.BufferAttribute(colours, 3));
      material = new THREE.PointsMaterial({ size, vertexColors: true });
    } else {
      material = new THREE.PointsMaterial({ size, color: colour });
    }
    this.layers.add(new THREE.Points(geometry, material));
  }

  addBox(box) {
    const [x, y, z] = box.extents;
    const geometry = new THREE.BoxGeometry(x, y, z);
    const [cx, cy, cz] = box.center || [0, 0, 0]; // the box's centre in the model frame
    geometry.translate(cx, cy, cz);
    const edges = new THREE.LineSegments(new THREE.EdgesGeometry(geometry),
      new THREE.LineBasicMaterial({ color: 0x1adb5a }));
    edges.matrixAutoUpdate = false;
    edges.matrix.copy(matrix4(box.T_world_obj));
    this.layers.add(edges);
  }

  addGrasp(grasp) {
    // a parallel gripper in the TCP frame: two fingers either side of the closing axis (y), reaching
    // to the TCP along the approach (z), a palm behind them and the wrist behind the palm
    const half = grasp.opening / 2, finger = 0.05, t = 0.01;
    const material = new THREE.MeshBasicMaterial({ color: 0xff9a1a, transparent: true, opacity: 0.85 });
    const gripper = new THREE.Group();
    const part = (sx, sy, sz, x, y, z) => {
      const mesh = new THREE.Mesh(new THREE.BoxGeometry(sx, sy, sz), material);
      mesh.position.set(x, y, z);
      gripper.add(mesh);
    };
    part(0.02, t, finger, 0, -half - t / 2, -finger / 2);
    part(0.02, t, finger, 0, half + t / 2, -finger / 2);
    part(0.02, 2 * half + 2 * t, t, 0, 0, -finger - t / 2);
    part(0.03, 0.03, 0.06, 0, 0, -finger - t - 0.03);
    gripper.matrixAutoUpdate = false;
    gripper.matrix.copy(matrix4(grasp.T_world_tcp));
    this.layers.add(gripper);
  }

  // Look at what the turn is about (once per turn, so a view the user turned is not taken away).
  focus(msg) {
    const T = (msg.box && msg.box.T_world_obj) || (msg.grasp && msg.grasp.T_world_tcp);
    if (!T || this.focused === T.toString()) return;
    this.focused = T.toString();
    const at = new THREE.Vector3(T[0][3], T[1][3], T[2][3]);
    this.camera.position.copy(at).add(new THREE.Vector3(0.55, 0.0, 0.4));
    this.controls.target.copy(at);
    this.controls.update();
  }

  draw() { this.renderer.render(this.scene, this.camera); }
}
