// The parts of three.js that viewer.js uses; build_three.sh bundles them into three.min.js.
export {
  AmbientLight, AxesHelper, BoxGeometry, BufferAttribute, BufferGeometry, Color,
  DirectionalLight, EdgesGeometry, Group, LineBasicMaterial, LineSegments, Matrix4, Mesh,
  MeshLambertMaterial, PerspectiveCamera, Points, PointsMaterial, Raycaster, Scene, Vector2,
  Vector3, WebGLRenderer,
} from "three";
export { OrbitControls } from "three/addons/controls/OrbitControls.js";
