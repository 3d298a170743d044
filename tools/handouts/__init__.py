"""The PDF handouts, built in stages, one module each.

* :mod:`~tools.handouts.editions` -- what each edition prints (student, code, solutions);
* :mod:`~tools.handouts.inputs` -- limits checked before pandoc: images, cells, sizes;
* :mod:`~tools.handouts.printable` -- outputs cut, cleaned and made safe to typeset;
* :mod:`~tools.handouts.translate` -- the Japanese notebook from the English one and a catalog;
* :mod:`~tools.handouts.typeset` -- pandoc to Typst, Typst to PDF;
* :mod:`~tools.handouts.schedule` -- the slowest notebooks first;
* :mod:`~tools.handouts.kernel_zygote` -- kernels forked from one process that imported the libraries;
* :mod:`~tools.handouts.build` -- the command: check, execute, translate, typeset, write.

Run it as ``python -m tools.handouts`` from the repository's top folder.
"""
