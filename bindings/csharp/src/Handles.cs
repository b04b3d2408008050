// SafeHandles owning the library's opaque handles, so a handle is destroyed
// exactly once even when the owner is never disposed (finalizer) or an
// exception interrupts a call. Thread safety: release runs once, after every
// call that holds the handle has returned (SafeHandle reference counting).
using System;
using Microsoft.Win32.SafeHandles;

namespace Facetrack
{
    /// <summary>An ft_tracker*; released with ft_destroy.</summary>
    public sealed class TrackerHandle : SafeHandleZeroOrMinusOneIsInvalid
    {
        public TrackerHandle() : base(true) { }

        protected override bool ReleaseHandle()
        {
            NativeMethods.ft_destroy(handle);
            return true;
        }
    }

    /// <summary>An ft_mouse*; released with ft_mouse_destroy.</summary>
    public sealed class MouseHandle : SafeHandleZeroOrMinusOneIsInvalid
    {
        public MouseHandle() : base(true) { }

        protected override bool ReleaseHandle()
        {
            NativeMethods.ft_mouse_destroy(handle);
            return true;
        }
    }
}
