import sys
from paraview.simple import Xdmf3ReaderS
from paraview import servermanager as sm
r = Xdmf3ReaderS(FileName=[sys.argv[1]])
r.UpdatePipelineInformation()
ts = list(r.TimestepValues)
print('steps %d' % len(ts))
for t in ts:
    r.UpdatePipeline(t)
    d = sm.Fetch(r)
    it = d.NewIterator(); it.InitTraversal(); out = []
    while not it.IsDoneWithTraversal():
        b = it.GetCurrentDataObject()
        out.append('%d/%d/%.3f' % (b.GetNumberOfPoints(), b.GetNumberOfCells(), b.GetBounds()[1]))
        it.GoToNextItem()
    print('t=%.17g %s' % (t, ' '.join(out)))
