# Off-screen and on-screen OpenGL 3.3 drawing of a core state and of plots.
# (the renderer lands here)
