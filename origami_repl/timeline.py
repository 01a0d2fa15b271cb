"""From a document's steps to drawn frames: global frame numbering, the mesh each frame is drawn
with, and rendering through the emulated frame store.

Frame numbers count the whole animation from 1; consecutive steps share their key frame, so frame
1 is the flat sheet and the last frame is the end of the last step. `STEP.FRAME` addresses a
frame inside a step (both 1-based). Every frame is computed from its step's start state.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterator

import numpy as np

from .display.palette import Palette
from .display.projection import View, fit_view
from .display.render import render
from .display.scene import Scene
from .document import Document
from .errors import StepNotFound
from .paper.motion import Step
from .paper.sheet import Sheet


@dataclass(frozen=True)
class FrameRef:
    """Where a frame is: step index (0-based; -1 for the bare sheet before any step), frame j."""

    step: int
    j: int


def scene_for(sheet: Sheet, layer: np.ndarray | None = None) -> Scene:
    """The renderer's view of a sheet's mesh (fan-triangulated convex faces)."""
    tris, owner = [], []
    for f, cyc in enumerate(sheet.faces):
        c = list(cyc)
        for k in range(1, len(c) - 1):
            tris.append((c[0], c[k], c[k + 1]))
            owner.append(f)
    ev, ef = sheet.interior_edges
    creased = np.array([tuple(e) in sheet.creases for e in ev.tolist()], dtype=bool)
    return Scene(
        triangles=np.array(tris, dtype=int).reshape(-1, 3),
        triangle_face=np.array(owner, dtype=int),
        face_area=sheet.face_areas,
        face_layer=sheet.layer if layer is None else layer,
        edge_faces=ef,
        edge_vertices=ev,
        edge_creased=creased,
    )


def frame_refs(doc: Document) -> list[FrameRef]:
    """Every frame of the animation in order, shared keys once."""
    if not doc.steps:
        return [FrameRef(-1, 1)]
    refs = [FrameRef(0, 1)]
    for i, step in enumerate(doc.steps):
        refs.extend(FrameRef(i, j) for j in range(2, step.frames + 1))
    return refs


def resolve(doc: Document, step: int | None, frame: int | None) -> FrameRef:
    """STEP.FRAME (1-based, as the user types them) -> FrameRef; None means the last."""
    if not doc.steps:
        if step not in (None, 0) or frame not in (None, 1):
            raise StepNotFound.only_the_sheet()
        return FrameRef(-1, 1)
    i = len(doc.steps) if step is None else step
    if not 1 <= i <= len(doc.steps):
        raise StepNotFound.step(i, len(doc.steps))
    n = doc.steps[i - 1].frames
    j = n if frame is None else frame
    if not 1 <= j <= n:
        raise StepNotFound.frame(i, n, j)
    return FrameRef(i - 1, j)


def positions_at(doc: Document, ref: FrameRef) -> tuple[Sheet, np.ndarray, np.ndarray]:
    """(mesh, positions (3, n), layer offsets (f,)) of a frame."""
    if ref.step < 0:
        sheet = doc.steps[0].start if doc.steps else doc.sheet
        return sheet, sheet.positions, sheet.layer
    step = doc.steps[ref.step]
    t = (ref.j - 1) / (step.frames - 1)
    # The end key is drawn with the end state's creases and layers (same mesh as the start).
    mesh = step.end if ref.j == step.frames else step.start
    return mesh, step.frame(ref.j, doc.settings.interp), step.layer_at(t)


def palette_of(doc: Document) -> Palette:
    s = doc.settings
    return Palette(front=s.front, back=s.back, background=s.background)


def view_of(doc: Document) -> View:
    """The view: the document's turns (`rotate`, `turn`) and tilt (`view`) about the sheet's
    centre, at the sheet's own framing, or a fit of the whole animation (also
    what `fit follow` falls back to where one view must serve every frame, e.g. the check).
    Computed once per document (documents never change), since a fit evaluates every frame."""
    cached = doc.__dict__.get("_view")
    if cached is None:
        cached = _compute_view(doc)
        doc.__dict__["_view"] = cached
    return cached


def _pivot(doc: Document) -> tuple[float, float, float]:
    size = doc.sheet.size
    return (size / 2.0, size / 2.0, 0.0)


def _step_clouds(doc: Document) -> list[np.ndarray]:
    """Each step's frames as one (3, frames x n) cloud: fit_view only needs the points."""
    return [f.transpose(1, 0, 2).reshape(3, -1)
            for f in (step.all_frames(doc.settings.interp) for step in doc.steps)]


def _compute_view(doc: Document) -> View:
    pivot = _pivot(doc)
    s = doc.settings
    if not s.fit:
        return View(theta_deg=s.view, pivot=pivot, rotate_deg=s.rotate, turn_deg=s.turn)
    clouds = _step_clouds(doc) or [doc.sheet.positions]
    return fit_view(np.concatenate(clouds, axis=1)[None], s.view, pivot, rotate_deg=s.rotate,
                    turn_deg=s.turn)


def _follow_keys(doc: Document) -> list[View]:
    """`fit follow`: one view per key (the flat sheet, then each step's end). Key k fits the
    steps on either side of it, so both views a step glides between hold all of its frames."""
    cached = doc.__dict__.get("_follow_keys")
    if cached is None:
        clouds = _step_clouds(doc)
        pivot = _pivot(doc)
        s = doc.settings
        cached = [fit_view(np.concatenate(clouds[max(k - 1, 0):k + 1], axis=1)[None],
                           s.view, pivot, rotate_deg=s.rotate, turn_deg=s.turn)
                  for k in range(len(clouds) + 1)]
        doc.__dict__["_follow_keys"] = cached
    return cached


def _glide(a: View, b: View, t: float) -> View:
    """The view a fraction t of the way from a to b, eased in and out (smoothstep), so the
    camera starts and stops gently at every key. Screen coordinates are affine in scale and
    centre, so a point inside the screen under both a and b stays inside all the way."""
    w = t * t * (3.0 - 2.0 * t)
    if w == 0.0:
        return a
    if w == 1.0:
        return b
    scale = a.scale + w * (b.scale - a.scale)
    centre = tuple(ca + w * (cb - ca) for ca, cb in zip(a.centre, b.centre))
    return View(theta_deg=a.theta_deg, pivot=a.pivot, scale=scale, centre=centre,
                rotate_deg=a.rotate_deg, turn_deg=a.turn_deg)


def _follows(doc: Document) -> bool:
    return doc.settings.fit == "follow" and bool(doc.steps)


def view_at(doc: Document, ref: FrameRef) -> View:
    """The view one frame is drawn with: the document's view, or with `fit follow` the
    camera's place at that frame."""
    if not _follows(doc):
        return view_of(doc)
    keys = _follow_keys(doc)
    if ref.step < 0:
        return keys[0]
    step = doc.steps[ref.step]
    return _glide(keys[ref.step], keys[ref.step + 1], (ref.j - 1) / (step.frames - 1))


def render_ref(doc: Document, ref: FrameRef, view: View | None = None):
    """The frame store image of one frame."""
    mesh, pos, layer = positions_at(doc, ref)
    return render(scene_for(mesh, layer), pos, view or view_at(doc, ref), palette_of(doc),
                  outlines=doc.settings.outlines)


def iter_frames(doc: Document, view: View | None = None) -> Iterator:
    """Every frame store image of the animation, in order, each step evaluated at once."""
    pal = palette_of(doc)
    if not doc.steps:
        yield render(scene_for(doc.sheet), doc.sheet.positions, view or view_of(doc), pal,
                     outlines=doc.settings.outlines)
        return
    follow = view is None and _follows(doc)
    view = view or view_of(doc)
    for i, step in enumerate(doc.steps):
        poses = step.all_frames(doc.settings.interp)
        scenes: dict[tuple, Scene] = {}  # one scene per layer order the step draws with
        first = 0 if i == 0 else 1
        for j in range(first, step.frames):
            t = j / (step.frames - 1)
            layer = step.layer_at(t)
            mesh = step.end if j == step.frames - 1 else step.start
            key = (id(layer), mesh is step.end)
            if key not in scenes:
                scenes[key] = scene_for(mesh, layer)
            here = view_at(doc, FrameRef(i, j + 1)) if follow else view
            yield render(scenes[key], poses[j], here, pal, outlines=doc.settings.outlines)


def step_of_frame(doc: Document, number: int) -> FrameRef:
    """Global frame number (1-based) -> FrameRef."""
    refs = frame_refs(doc)
    if not 1 <= number <= len(refs):
        raise IndexError(f"frame {number} is outside 1..{len(refs)}")
    return refs[number - 1]


def steps_table(doc: Document) -> list[tuple[int, str, int, int]]:
    """(step number, command text, frames, first global frame) for each step."""
    out, first = [], 1
    for i, step in enumerate(doc.steps, start=1):
        out.append((i, step.text, step.frames, first))
        first += step.frames - 1
    return out


__all__ = ["FrameRef", "frame_refs", "iter_frames", "positions_at", "render_ref", "resolve", "scene_for", "view_at", "view_of", "steps_table", "step_of_frame", "Step"]
