"""Figures for the book: static renderings, interactive 3D views and 2D drawings.

Three helpers cover what the chapters draw:

- :func:`show_mesh` renders a triangle mesh with PyVista off screen and returns a PNG image
  (an :class:`IPython.display.Image`), which a notebook shows as ``image/png`` output and the
  built book as an ``<img>``.  :func:`render_png` returns the PNG bytes themselves.
- :func:`interactive_mesh` returns a rotatable plotly ``Mesh3d`` view whose HTML loads the
  plotly.js bundle that the book serves itself (no CDN); it is wrapped in
  ``<div class="ddg-interactive">`` so that the browser test can find and check it.
- :func:`plot_triangles_2d` draws planar triangles (a one-ring, a single triangle with its
  angles, ...) with matplotlib.

PyVista, plotly, matplotlib and IPython are imported inside the functions, so ``import ddg``
stays light.

Examples
--------
>>> import numpy as np
>>> V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]])
>>> F = np.array([[0, 1, 2]])
>>> view = interactive_mesh(V, F, title="one triangle")
>>> html = view._repr_html_()
>>> '<div class="ddg-interactive"' in html
True
>>> "cdn" in html.lower()
False
"""

from __future__ import annotations

import html as _html
import io
import json
import uuid

import numpy as np

__all__ = [
    "interactive_mesh",
    "interactive_mesh_sequence",
    "InteractiveView",
    "MAX_INTERACTIVE_FACES",
    "plot_triangles_2d",
    "PLOTLY_BUNDLE",
    "render_png",
    "show_mesh",
]

#: Largest number of faces :func:`interactive_mesh` accepts; larger meshes would make the
#: page heavier than the book's budget of 2 MB per page.  Decimate or subdivide less.
MAX_INTERACTIVE_FACES = 60_000

#: Path of the plotly.js bundle relative to the root of the built site (served by the book
#: through Sphinx's ``html_extra_path``; see ``scripts/build-book``).
PLOTLY_BUNDLE = "_vendor/plotly/plotly-gl3d.min.js"


def _as_mesh(V, F):
    V = np.asarray(V, dtype=float)
    F = np.asarray(F)
    if V.ndim != 2 or V.shape[1] not in (2, 3):
        raise ValueError(f"V must have shape (n, 3) (or (n, 2)), got {V.shape}")
    if V.shape[1] == 2:
        V = np.column_stack([V, np.zeros(len(V))])
    if F.ndim != 2 or F.shape[1] != 3:
        raise ValueError(f"F must have shape (m, 3), got {F.shape}")
    if not np.issubdtype(F.dtype, np.integer):
        if F.size and not np.all(F == np.round(F)):
            raise ValueError("F must contain integer vertex indices")
        F = F.astype(np.int64)
    if F.size and (F.min() < 0 or F.max() >= len(V)):
        raise ValueError(f"F refers to vertices outside 0..{len(V) - 1}")
    if not np.all(np.isfinite(V)):
        raise ValueError("V contains non-finite coordinates")
    return V, F


def _scalar_location(scalars, V, F):
    """Return (values, 'vertex'|'cell') for per-vertex or per-face scalars."""
    s = np.asarray(scalars, dtype=float).ravel()
    if len(s) == len(V) and len(s) == len(F):
        return s, "vertex"  # ambiguous: per-vertex wins, as in PyVista
    if len(s) == len(V):
        return s, "vertex"
    if len(s) == len(F):
        return s, "cell"
    raise ValueError(
        f"scalars must have one value per vertex ({len(V)}) or per face ({len(F)}), "
        f"got {len(s)}"
    )


# ----------------------------------------------------------------------------------------
# Static images (PyVista, off screen)
# ----------------------------------------------------------------------------------------

def _scalar_bar_layout(window_size, title, *, font_size=14, label_chars=8):
    """PyVista ``scalar_bar_args`` that keep the vertical colour bar inside the image.

    VTK places a vertical bar's labels to its right and centres its title above it; with
    the default placement both are cut off at the right edge of smaller images. The bar is
    moved left by the width its labels and title need (estimated from the font size: about
    0.6 em per character), with labels in ``%.3g``.
    """
    width_px = float(window_size[0])
    char = 0.6 * font_size
    bar = max(12.0, 0.03 * width_px)
    labels = label_chars * char
    title_half = 0.5 * len(title or "") * char
    right = max(bar + labels, 0.5 * bar + title_half) + 8.0
    x = max(0.5, 1.0 - right / width_px)
    return {"title": title or "", "vertical": True, "color": "black",
            "position_x": x, "position_y": 0.12, "width": bar / width_px, "height": 0.72,
            "title_font_size": font_size, "label_font_size": font_size, "fmt": "%.3g",
            "n_labels": 5, "bold": False}


def render_png(V, F, scalars=None, *, normals=None, edges=True, cmap="viridis",
               window_size=(800, 500), camera=None, title=None, clim=None,
               scalar_bar_title=None, color="#d8dde6", normal_scale=None,
               background="white", smooth_shading=False, zoom=1.2,
               palette=True) -> bytes:
    """Render a triangle mesh off screen with PyVista and return the PNG bytes.

    Parameters
    ----------
    V : (n, 3) array_like
        Vertex positions (``(n, 2)`` is padded with zeros).
    F : (m, 3) array_like of int
        Triangles, counter-clockwise seen from outside.
    scalars : (n,) or (m,) array_like, optional
        Values per vertex or per face, colored with `cmap`.
    normals : (n, 3) or (m, 3) array_like, optional
        Vectors drawn as arrows at the vertices (``n`` rows) or face centroids (``m`` rows).
    edges : bool
        Draw the mesh edges.
    cmap : str
        Matplotlib colormap name for `scalars`.
    window_size : (int, int)
        Image size in pixels.
    camera : str or list, optional
        A PyVista camera position: ``"xy"``, ``"xz"``, ``"iso"``, ... or
        ``[position, focal_point, view_up]``.  Default: isometric.
    title : str, optional
        Text drawn in the upper left corner.
    clim : (float, float), optional
        Color range for `scalars`.
    scalar_bar_title : str, optional
        Title of the color bar (default: no title).
    color : str
        Surface color when no `scalars` are given.
    normal_scale : float, optional
        Length of the normal arrows (default: 8 % of the bounding box diagonal).
    background : str
        Background color.
    smooth_shading : bool
        Phong shading instead of flat shading.
    zoom : float, optional
        Camera zoom factor applied after fitting the mesh into the view (``None`` or 1: the
        default fit of PyVista, which leaves a wide margin).
    palette : bool
        Store the PNG with a 256-colour palette (about 4x smaller, which keeps chapters with
        many figures inside the book's page budget); ``False`` keeps full RGB.

    Returns
    -------
    bytes
        A PNG image.
    """
    import pyvista as pv

    V, F = _as_mesh(V, F)
    faces = np.column_stack([np.full(len(F), 3), F]).ravel()
    mesh = pv.PolyData(V, faces)
    plotter = pv.Plotter(off_screen=True, window_size=list(window_size))
    try:
        plotter.set_background(background)
        kw = dict(show_edges=edges, edge_color="#333333", line_width=1,
                  smooth_shading=smooth_shading, lighting=True)
        if scalars is not None:
            s, where = _scalar_location(scalars, V, F)
            if where == "vertex":
                mesh.point_data["values"] = s
            else:
                mesh.cell_data["values"] = s
            plotter.add_mesh(
                mesh, scalars="values", preference="point" if where == "vertex" else "cell",
                cmap=cmap, clim=clim,
                scalar_bar_args=_scalar_bar_layout(window_size, scalar_bar_title),
                **kw)
        else:
            plotter.add_mesh(mesh, color=color, **kw)
        if normals is not None:
            N = np.asarray(normals, dtype=float)
            if N.shape == (len(V), 3):
                origins = V
            elif N.shape == (len(F), 3):
                origins = V[F].mean(axis=1)
            else:
                raise ValueError(
                    f"normals must have shape ({len(V)}, 3) or ({len(F)}, 3), got {N.shape}")
            diag = float(np.linalg.norm(V.max(axis=0) - V.min(axis=0))) or 1.0
            scale = normal_scale if normal_scale is not None else 0.08 * diag
            plotter.add_arrows(origins, N, mag=scale, color="#c0392b")
        if title:
            plotter.add_text(title, position="upper_left", font_size=12, color="black")
        if camera is None:
            plotter.camera_position = "iso"
        else:
            plotter.camera_position = camera
        plotter.reset_camera()
        if zoom:
            plotter.camera.zoom(zoom)
        img = plotter.screenshot(return_img=True)
    finally:
        plotter.close()
    from PIL import Image as _PILImage

    pil = _PILImage.fromarray(np.asarray(img)).convert("RGB")
    if palette:
        pil = pil.quantize(colors=256, method=_PILImage.Quantize.FASTOCTREE,
                           dither=_PILImage.Dither.NONE)
    buf = io.BytesIO()
    pil.save(buf, format="PNG", optimize=True)
    return buf.getvalue()


def show_mesh(V, F, scalars=None, *, normals=None, edges=True, cmap="viridis",
              window_size=(800, 500), camera=None, title=None, **kwargs):
    """Render a triangle mesh off screen and return it as a displayable PNG image.

    The result is an :class:`IPython.display.Image`; as the last expression of a notebook
    cell it becomes an ``image/png`` output, i.e. an ``<img>`` in the built book.  All
    parameters are those of :func:`render_png`.

    Returns
    -------
    IPython.display.Image
    """
    from IPython.display import Image

    png = render_png(V, F, scalars, normals=normals, edges=edges, cmap=cmap,
                     window_size=window_size, camera=camera, title=title, **kwargs)
    return Image(data=png, format="png")


# ----------------------------------------------------------------------------------------
# Interactive views (plotly Mesh3d, bundle served by the book)
# ----------------------------------------------------------------------------------------

# Loads the locally served plotly bundle once per page, then draws every pending view.
# Sphinx >= 7.2 writes the path from a page to the site root into <html data-content_root>,
# so the same output works at every depth of the built site.
_LOADER = """(function () {
  var root = document.documentElement.getAttribute("data-content_root");
  var target = document.getElementById("%(id)s");
  var spec = JSON.parse(document.getElementById("%(id)s-spec").textContent);
  function draw() {
    window.Plotly.newPlot(target, spec.data, spec.layout, spec.config);
  }
  if (window.Plotly) { draw(); return; }
  if (root === null) {
    target.innerHTML = '<p class="ddg-fallback">This interactive view is drawn in the built '
      + 'book (scripts/build-book).</p>';
    return;
  }
  if (!window.__ddgPlotly) {
    window.__ddgPlotly = new Promise(function (resolve, reject) {
      var s = document.createElement("script");
      s.src = root + "%(bundle)s";
      s.onload = resolve;
      s.onerror = function () { reject(new Error("could not load " + s.src)); };
      document.head.appendChild(s);
    });
  }
  window.__ddgPlotly.then(draw);
})();"""


class InteractiveView:
    """A rotatable 3D view; its ``_repr_html_`` is what a notebook cell displays.

    Attributes
    ----------
    figure : plotly.graph_objects.Figure
        The underlying plotly figure (for further customisation before display).
    height : int
        Height of the view in pixels.
    """

    def __init__(self, figure, height: int = 450, n_faces: int | None = None,
                 caption: str | None = None):
        self.figure = figure
        self.height = int(height)
        self.n_faces = n_faces
        self.caption = caption

    def to_html(self) -> str:
        """Return the HTML fragment: a ``div.ddg-interactive`` with data and loader.

        With a caption the view is wrapped in ``<figure class="ddg-interactive-figure">``
        and the caption (plain text, escaped) becomes its ``<figcaption>``.
        """
        view_id = "ddg-view-" + uuid.uuid4().hex[:12]
        spec = json.loads(self.figure.to_json())
        spec["config"] = {"responsive": True, "displaylogo": False,
                          "modeBarButtonsToRemove": ["toImage"]}
        payload = json.dumps(spec, separators=(",", ":"))
        # keep "</script>" and HTML comments out of the JSON script block
        payload = payload.replace("</", "<\\/").replace("<!--", "<\\!--")
        script = _LOADER % {"id": view_id, "bundle": PLOTLY_BUNDLE}
        view = (
            f'<div class="ddg-interactive" style="height:{self.height}px">'
            f'<div id="{view_id}" class="ddg-plot" style="height:{self.height}px"></div>'
            f'<script type="application/json" id="{view_id}-spec">{payload}</script>'
            f"<script>{script}</script>"
            "</div>"
        )
        if not self.caption:
            return view
        return (f'<figure class="ddg-interactive-figure">{view}'
                f"<figcaption>{_html.escape(self.caption)}</figcaption></figure>")

    def _repr_html_(self) -> str:
        return self.to_html()

    def __repr__(self) -> str:
        return f"<InteractiveView: {self.n_faces} faces, height {self.height}px>"


def _compact_ints(a: np.ndarray) -> np.ndarray:
    a = np.asarray(a)
    if a.size == 0 or a.max() < 2**16:
        return a.astype(np.uint16)
    return a.astype(np.uint32)


def interactive_mesh(V, F, scalars=None, *, height=450, title=None, flat_shading=True,
                     color="#9db4d3", colorscale="Viridis", cmin=None, cmax=None,
                     colorbar_title=None, wireframe=False, max_faces=MAX_INTERACTIVE_FACES,
                     aspectmode="data", caption=None) -> InteractiveView:
    """Return a rotatable 3D view of a triangle mesh for the built book.

    The view is a plotly ``Mesh3d``.  Coordinates are stored as float32 (about 7
    significant digits) and indices as uint16/uint32 in plotly's binary JSON encoding, so
    a 60k-face mesh adds well under 1.5 MB to the page.  The HTML does not embed plotly.js:
    it loads the bundle the book serves at ``PLOTLY_BUNDLE`` (relative to the site root),
    once per page, and it never refers to a CDN.

    Parameters
    ----------
    V : (n, 3) array_like
        Vertex positions.
    F : (m, 3) array_like of int
        Triangles.
    scalars : (n,) or (m,) array_like, optional
        Values per vertex or per face, colored with `colorscale`.
    height : int
        Height in pixels.
    title : str, optional
        Title above the view.
    flat_shading : bool
        Flat (per-face) shading, which shows the facets of the mesh.
    color : str
        Surface color when no `scalars` are given.
    colorscale : str
        Plotly colorscale for `scalars`.
    cmin, cmax : float, optional
        Color range for `scalars`.
    colorbar_title : str, optional
        Title of the color bar.
    wireframe : bool
        Also draw the edges (only sensible for small meshes; at most 20k edges).
    max_faces : int
        Largest accepted face count.
    aspectmode : str
        Plotly scene aspect mode (``"data"`` keeps proportions).
    caption : str, optional
        Caption of the view (plain text): the view becomes a ``<figure>`` with this
        ``<figcaption>``, as every figure of the book has one.

    Returns
    -------
    InteractiveView
        Displays itself as HTML (``text/html``) in a notebook and in the built book.

    Raises
    ------
    ValueError
        If the mesh has more than `max_faces` faces (decimate it first, e.g. with
        ``trimesh.Trimesh(V, F).simplify_quadric_decimation``, or subdivide less), or if
        the arrays are malformed.
    """
    import plotly.graph_objects as go

    V, F = _as_mesh(V, F)
    if len(F) > max_faces:
        raise ValueError(
            f"the mesh has {len(F)} faces; interactive views accept at most {max_faces} "
            "to keep the page under the book's 2 MB budget — decimate the mesh or use a "
            "coarser one (show_mesh renders large meshes as a static image)"
        )
    Vf = V.astype(np.float32)
    Fi = _compact_ints(F)
    mesh_kw = dict(x=Vf[:, 0], y=Vf[:, 1], z=Vf[:, 2], i=Fi[:, 0], j=Fi[:, 1], k=Fi[:, 2],
                   flatshading=bool(flat_shading), hoverinfo="skip",
                   lighting=dict(ambient=0.45, diffuse=0.7, specular=0.15, roughness=0.6),
                   name="mesh")
    if scalars is not None:
        s, where = _scalar_location(scalars, V, F)
        mesh_kw.update(intensity=s.astype(np.float32),
                       intensitymode="vertex" if where == "vertex" else "cell",
                       colorscale=colorscale, cmin=cmin, cmax=cmax,
                       colorbar=dict(title=dict(text=colorbar_title or "")),
                       showscale=True)
    else:
        mesh_kw.update(color=color)
    traces = [go.Mesh3d(**mesh_kw)]
    if wireframe:
        E = np.unique(np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]),
                              axis=1), axis=0)
        if len(E) > 20_000:
            raise ValueError(f"wireframe=True draws at most 20000 edges, the mesh has {len(E)}")
        P = np.full((len(E) * 3, 3), np.nan, dtype=np.float32)
        P[0::3] = Vf[E[:, 0]]
        P[1::3] = Vf[E[:, 1]]
        traces.append(go.Scatter3d(x=P[:, 0], y=P[:, 1], z=P[:, 2], mode="lines",
                                   line=dict(color="#333333", width=2), hoverinfo="skip",
                                   name="edges", showlegend=False))
    fig = go.Figure(traces)
    fig.update_layout(
        height=int(height), margin=dict(l=0, r=0, t=40 if title else 0, b=0),
        title=dict(text=_html.escape(title)) if title else None,
        scene=dict(aspectmode=aspectmode,
                   xaxis=dict(visible=False), yaxis=dict(visible=False),
                   zaxis=dict(visible=False)),
        paper_bgcolor="white", showlegend=False,
    )
    return InteractiveView(fig, height=height, n_faces=len(F), caption=caption)


def interactive_mesh_sequence(shapes, F, scalars=None, *, labels=None, height=480, title=None,
                              color="#9db4d3", colorscale="Viridis", cmin=None, cmax=None,
                              colorbar_title=None, slider_prefix="shape ",
                              max_faces=MAX_INTERACTIVE_FACES, caption=None) -> InteractiveView:
    """A rotatable 3D view of a sequence of meshes with one connectivity, with a slider.

    For discrete paths (geodesics, EXP sequences, animations): the slider switches the
    vertex positions (and colours) of one plotly ``Mesh3d`` in the browser, so it works in the
    static book without a kernel. The axes keep one box for the whole sequence (the shapes
    do not jump while sliding).

    Parameters
    ----------
    shapes : (K, n, 3) array_like
        The vertex positions of each shape.
    F : (m, 3) array_like of int
        The common triangles.
    scalars : (K, n) or (K, m) array_like, optional
        Values per vertex or per face of each shape; the colour range is shared (``cmin``,
        ``cmax`` default to the range over all shapes).
    labels : sequence of str, optional
        Slider labels (default ``"0" … "K-1"``).
    height, title, color, colorscale, colorbar_title, max_faces, caption
        As :func:`interactive_mesh`.
    slider_prefix : str
        Text before the current label above the slider.

    Returns
    -------
    InteractiveView

    Raises
    ------
    ValueError
        Malformed arrays, labels of the wrong length, or too many faces.
    """
    import plotly.graph_objects as go

    P = np.asarray(shapes, dtype=float)
    if P.ndim != 3 or P.shape[2] != 3 or P.shape[0] < 1:
        raise ValueError(f"shapes must have shape (K, n, 3), got {P.shape}")
    if not np.all(np.isfinite(P)):
        raise ValueError("shapes have non-finite coordinates")
    V0, F = _as_mesh(P[0], F)
    if len(F) > max_faces:
        raise ValueError(f"the mesh has {len(F)} faces; interactive views accept at most "
                         f"{max_faces}")
    K = P.shape[0]
    labels = [str(k) for k in range(K)] if labels is None else [str(x) for x in labels]
    if len(labels) != K:
        raise ValueError(f"labels must have one entry per shape ({K}), got {len(labels)}")
    S = None
    if scalars is not None:
        S = np.asarray(scalars, dtype=float)
        if S.ndim != 2 or S.shape[0] != K or S.shape[1] not in (P.shape[1], len(F)):
            raise ValueError(f"scalars must have shape ({K}, n) or ({K}, m), got {S.shape}")
        if not np.all(np.isfinite(S)):
            raise ValueError("scalars have non-finite values")
        where = "vertex" if S.shape[1] == P.shape[1] else "cell"
        cmin = float(S.min()) if cmin is None else float(cmin)
        cmax = float(S.max()) if cmax is None else float(cmax)

    def rounded(a):      # float32 precision, as plain JSON numbers (slider arguments)
        return [float(f"{v:.7g}") for v in np.asarray(a, dtype=np.float32)]

    Fi = _compact_ints(F)
    P32 = P.astype(np.float32)
    mesh_kw = dict(x=P32[0, :, 0], y=P32[0, :, 1], z=P32[0, :, 2], i=Fi[:, 0], j=Fi[:, 1], k=Fi[:, 2], flatshading=True, hoverinfo="skip",
                   lighting=dict(ambient=0.45, diffuse=0.7, specular=0.15, roughness=0.6),
                   name="mesh")
    if S is not None:
        mesh_kw.update(intensity=S[0].astype(np.float32), intensitymode=where,
                       colorscale=colorscale,
                       cmin=cmin, cmax=cmax, showscale=True,
                       colorbar=dict(title=dict(text=colorbar_title or "")))
    else:
        mesh_kw.update(color=color)
    steps = []
    for k in range(K):
        upd = {"x": [rounded(P[k, :, 0])], "y": [rounded(P[k, :, 1])],
               "z": [rounded(P[k, :, 2])]}
        if S is not None:
            upd["intensity"] = [rounded(S[k])]
        steps.append(dict(method="restyle", args=[upd, [0]], label=labels[k]))
    lo, hi = P.reshape(-1, 3).min(axis=0), P.reshape(-1, 3).max(axis=0)
    pad = 0.03 * float(np.max(hi - lo)) + 1e-12
    lo, hi = lo - pad, hi + pad
    ext = hi - lo
    ratio = ext / ext.max()
    axes = {f"{c}axis": dict(visible=False, range=[float(lo[i]), float(hi[i])], autorange=False)
            for i, c in enumerate("xyz")}
    fig = go.Figure([go.Mesh3d(**mesh_kw)])
    fig.update_layout(
        height=int(height), margin=dict(l=0, r=0, t=40 if title else 0, b=10),
        title=dict(text=_html.escape(title)) if title else None,
        scene=dict(aspectmode="manual", aspectratio=dict(x=float(ratio[0]), y=float(ratio[1]),
                                                         z=float(ratio[2])), **axes),
        sliders=[dict(active=0, steps=steps, pad=dict(t=10, b=10),
                      currentvalue=dict(prefix=slider_prefix))],
        paper_bgcolor="white", showlegend=False,
    )
    return InteractiveView(fig, height=height, n_faces=len(F), caption=caption)


# ----------------------------------------------------------------------------------------
# 2D drawings (matplotlib)
# ----------------------------------------------------------------------------------------

def plot_triangles_2d(V2, F, ax=None, *, scalars=None, cmap="viridis", labels=True,
                      face_labels=False, highlight=None, edgecolor="#333333",
                      facecolor="#dbe4f0", title=None, fontsize=10):
    """Draw planar triangles (a one-ring, a flap, a single triangle) with matplotlib.

    Parameters
    ----------
    V2 : (n, 2) array_like
        Vertex positions in the plane (extra columns are ignored).
    F : (m, 3) array_like of int
        Triangles.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; a new figure is made if omitted.
    scalars : (m,) array_like, optional
        One value per face, colored with `cmap`.
    cmap : str
        Colormap for `scalars`.
    labels : bool
        Write the vertex indices next to the vertices.
    face_labels : bool
        Write the face indices at the centroids.
    highlight : sequence of int, optional
        Faces to draw in a highlight color.
    edgecolor, facecolor : str
        Colors of edges and faces.
    title : str, optional
        Axes title.
    fontsize : float
        Font size of the labels.

    Returns
    -------
    matplotlib.axes.Axes
    """
    import matplotlib.pyplot as plt
    from matplotlib.collections import PolyCollection

    V2 = np.asarray(V2, dtype=float)[:, :2]
    F = np.asarray(F, dtype=int)
    if ax is None:
        _, ax = plt.subplots(figsize=(4.5, 4.5))
    polys = V2[F]
    if scalars is not None:
        coll = PolyCollection(polys, array=np.asarray(scalars, dtype=float), cmap=cmap,
                              edgecolors=edgecolor, linewidths=1.2)
    else:
        colors = [facecolor] * len(F)
        for f in (highlight or ()):
            colors[f] = "#f4c27a"
        coll = PolyCollection(polys, facecolors=colors, edgecolors=edgecolor, linewidths=1.2)
    ax.add_collection(coll)
    ax.plot(V2[:, 0], V2[:, 1], "o", color=edgecolor, markersize=3)
    if labels:
        c = V2[np.unique(F)].mean(axis=0)
        span = float(np.ptp(V2, axis=0).max()) or 1.0
        for v in np.unique(F):
            d = V2[v] - c
            nd = np.linalg.norm(d)
            off = d / nd * 0.04 * span if nd > 0 else np.array([0.0, 0.04 * span])
            ax.annotate(str(v), V2[v] + off, ha="center", va="center", fontsize=fontsize)
    if face_labels:
        for f, tri in enumerate(polys):
            ax.annotate(f"f{f}", tri.mean(axis=0), ha="center", va="center",
                        fontsize=fontsize * 0.9, color="#555555")
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.margins(0.08)
    ax.set_axis_off()
    if title:
        ax.set_title(title)
    return ax
