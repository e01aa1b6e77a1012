"""Provokes one OpenGL error on purpose (run by TestOpenGLErrorCheck.cmake, which checks that the
output matches the pattern every rendering test fails on).

vtkOpenGLState::vtkglDepthFunc passes an invalid enum to glDepthFunc: GL_INVALID_ENUM, which
VTK's state checks log ("Error glDepthFunc ... OpenGL errors detected") and Mesa prints with
MESA_DEBUG=1 ("Mesa: User error: GL_INVALID_ENUM in glDepthFunc").
"""
import vtkmodules.vtkRenderingOpenGL2  # noqa: F401
from vtkmodules.vtkRenderingCore import vtkRenderer, vtkRenderWindow

ren = vtkRenderer()
rw = vtkRenderWindow()
rw.SetOffScreenRendering(1)
rw.SetSize(32, 32)
rw.AddRenderer(ren)
rw.Render()
rw.MakeCurrent()
state = rw.GetState()
state.vtkglDepthFunc(0x1234)  # not a comparison function
state.vtkglDepthFunc(0x0201)  # GL_LESS again; VTK checks for errors after each call
print("provoked one GL_INVALID_ENUM")
