"""The display layer (paper section 5): one frame of positions in, a 9-bit-plane frame store out.

    scene       what the renderer is told about a mesh (built by the fold engine)
    framestore  the 256 x 256 frame store of 9 bit-planes, and its 24-bit view
    palette     colours as 3-bit levels, shading by brightness, colour names
    projection  rotation about x and orthographic projection; face side, brightness, overlap
    raster      z-buffer rasterisation of triangles into a face-id buffer
    outline     paper edges and crease lines from the face-id buffer
    render      the above put together: render(scene, positions, view, palette) -> FrameStore
    preview     a frame store as terminal text
    export      PNG, PNG sequences, GIF and APNG, written atomically

Nothing here prints, prompts or knows about folds; errors a user can cause are OrigamiErrors.
"""
