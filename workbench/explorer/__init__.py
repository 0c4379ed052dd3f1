"""The design explorer (``workbench explore``): a local web page that answers a design change with
its F-x loop, F-v peaks, chamber pressures and pantograph lowering while a control moves.

:mod:`.model` (the drawing -> a design -> every figure the page shows; no web code), :mod:`.page`
(the Bokeh document: controls, plots, sign-off numbers), :mod:`.server` (a Bokeh server on
127.0.0.1 and the browser).
"""
