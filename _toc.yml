# Table of contents of the book (Jupyter Book 1, sphinx-external-toc format).
format: jb-book
root: book/intro
parts:
  - caption: Getting started
    chapters:
      - file: book/how-to-use
      - file: book/notation
  - caption: Discrete surfaces
    chapters:
      - file: book/triangle-meshes
      - file: book/normals-and-averaging
  - caption: Calculus on meshes
    chapters:
      - file: book/functions-and-gradients
      - file: book/laplace-beltrami
  - caption: Curvature
    chapters:
      - file: book/smooth-surfaces
      - file: book/discrete-curvatures
  - caption: Convergence
    chapters:
      - file: book/convergence
  - caption: Elastic shells
    chapters:
      - file: book/elasticity
      - file: book/gamma-convergence
      - file: book/discrete-shells
  - caption: Shape space
    chapters:
      - file: book/geodesic-calculus
      - file: book/shell-space
  - caption: Back matter
    chapters:
      - file: book/references
