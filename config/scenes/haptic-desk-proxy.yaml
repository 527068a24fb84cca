# The geometric proxy of the haptic desk's background (dissertation §3.2.2): a plane for
# the desk, one for the wall, one average-depth plane for the shelf's books and the red
# box as a box - rough on purpose, as in Fig. 3.6 - sampled as a regular triangle mesh
# every `spacing` metres. Board frame. A plane is a corner and two edge vectors; a box
# its bottom-face centre, size and rpy_deg; `mesh: {vertices, triangles}` adds any other
# surface (its triangles subdivided to the spacing). Keys: runtime/ibr/proxy_mesh.hpp.
spacing: 0.08
planes:
  - {name: desk, origin: [-0.8, -0.54, 0.0], u: [1.6, 0.0, 0.0], v: [0.0, 1.04, 0.0]}
  - {name: wall, origin: [-0.8, 0.50, 0.0], u: [1.6, 0.0, 0.0], v: [0.0, 0.0, 0.8]}
  - {name: books, origin: [-0.58, 0.37, 0.0], u: [0.44, 0.0, 0.0], v: [0.0, 0.0, 0.34]}
boxes:
  - {name: red-box, position: [0.36, 0.30, 0.0], rpy_deg: [0, 0, -18], size: [0.18, 0.13, 0.12]}
