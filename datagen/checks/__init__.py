"""Checks of a written dataset: `verify` (every convention of a scene directory, and the recorded physics),
`stats` (what a dataset holds) and `preview` (contact sheets). They read scene directories through
`scene_dir.reader`; verify re-simulates poses with `physics`. Never imports the renderer: verify's re-cast
check takes its caster (render/recast.py) from the caller."""
