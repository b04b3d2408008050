// Console.cs - prints the head pose and animation units of every frame, from C#.
//
// Frames arrive as a stream of binary PPM images on stdin or in a file (what
// `facetrack decode clip.mp4` writes), so the example needs only the binding:
//
//     mcs -out:Console.exe ../../bindings/csharp/src/*.cs Console.cs
//     facetrack decode clip.mp4 | mono Console.exe -
//
// (libfacetrack.so must be where mono looks: LD_LIBRARY_PATH or next to the .exe.)
using System;
using System.IO;
using System.Text;
using Facetrack;

static class ConsoleExample
{
    // One "P6\n<w> <h>\n255\n<RGB bytes>" frame; false at the end of the stream.
    static bool ReadPpm(Stream s, ref byte[] pixels, out int width, out int height)
    {
        width = height = 0;
        string magic = Token(s);
        if (magic == null) return false;
        if (magic != "P6") throw new InvalidDataException("not a binary PPM stream");
        width = int.Parse(Token(s));
        height = int.Parse(Token(s));
        if (Token(s) != "255") throw new InvalidDataException("only 8-bit PPM is supported");
        int bytes = width * height * 3;
        if (pixels == null || pixels.Length != bytes) pixels = new byte[bytes];
        for (int got = 0; got < bytes;)
        {
            int n = s.Read(pixels, got, bytes - got);
            if (n <= 0) throw new EndOfStreamException("truncated PPM frame");
            got += n;
        }
        return true;
    }

    // The next whitespace-separated header token (consumes the one whitespace after it).
    static string Token(Stream s)
    {
        var sb = new StringBuilder();
        int c;
        while ((c = s.ReadByte()) != -1 && char.IsWhiteSpace((char)c)) { }
        for (; c != -1 && !char.IsWhiteSpace((char)c); c = s.ReadByte()) sb.Append((char)c);
        return sb.Length == 0 ? null : sb.ToString();
    }

    static int Main(string[] args)
    {
        if (args.Length != 1)
        {
            Console.Error.WriteLine("usage: mono Console.exe FRAMES.ppm|-");
            return 2;
        }
        Stream input = args[0] == "-" ? Console.OpenStandardInput() : File.OpenRead(args[0]);
        int frames = 0;
        try
        {
            using (var tracker = new Tracker())
            {
                byte[] pixels = null;
                int width, height;
                while (ReadPpm(input, ref pixels, out width, out height))
                {
                    tracker.Push(pixels, width, height, PixelFormat.Rgb24);
                    FaceState s = tracker.GetState();
                    if (s.IsTracking)
                        Console.WriteLine(string.Format(
                            "frame {0} yaw {1,6:F1} pitch {2,6:F1} roll {3,6:F1}  jaw_drop {4:F2} eyes_closed {5:F2} " +
                            "lip_stretcher {6:F2} brow_lowerer {7:F2}",
                            s.FrameIndex, s.Yaw, s.Pitch, s.Roll, s.JawDrop, s.EyesClosed, s.LipStretcher,
                            s.BrowLowerer));
                    else
                        Console.WriteLine("frame " + s.FrameIndex + " " + s.Tracking.ToString().ToLowerInvariant());
                    frames++;
                }
            }
        }
        catch (FacetrackException e)
        {
            Console.Error.WriteLine("facetrack error " + e.Status + ": " + e.Message);
            return 1;
        }
        return frames > 0 ? 0 : 1;
    }
}
