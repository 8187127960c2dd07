// placeholder: implemented in the OpenMesh bridge work
#include <aam/openmesh.h>
