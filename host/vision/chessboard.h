// The chessboard calibration target: its size, the board frame its corners are given in, and
// finding its inner corners in an image.
//
// Board frame. Look at the printed side with the board turned so that its rows of `cols`
// inner corners run left to right, and its columns of `rows` inner corners bottom to top.
// The origin is the lower-left inner corner; x points right along a row of corners, y up
// along a column, and z = x × y points out of the print, towards whoever looks at it. The
// corner square diagonally outside the origin (the lower-left square of the board) is black.
// Corner (c, r) is at (c * square_m, r * square_m, 0).
//
// The black corner square is what makes the frame unambiguous: with one of cols, rows odd and
// the other even, the board turned by 180° has a white square there, so every view of the
// board names the same physical corner as the origin. Finding it on a printed board: its two
// black corner squares are the ends of one side. With cols odd (a 9 x 6 board, 10 x 7
// squares) that side runs along y: hold it at the left. With rows odd it runs along x: hold
// it at the bottom. The origin is then the inner corner beside the lower-left black square.
//
// A board lying printed side up on the table with its x along the base x axis therefore has
// base_from_board = a pure translation to its origin corner (z = the board's thickness).
#pragma once
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

namespace apprentice::vision {

/// The size of a chessboard target.
struct ChessboardSpec {
  int cols = 9;             ///< inner corners along the board's x axis, >= 3
  int rows = 6;             ///< inner corners along its y axis, >= 3; cols + rows must be odd
  double square_m = 0.025;  ///< side of one square, metres
};

/// Throws Error when the spec cannot describe an unambiguous board: fewer than 3 inner
/// corners along a side, cols and rows both even or both odd, a square size that is not a
/// positive finite length.
void checkChessboardSpec(const ChessboardSpec& spec);

/// The inner corners in the board frame (z = 0), in the order findChessboard returns them:
/// row by row from the origin, x fastest; corner (c, r) is element r * cols + c.
std::vector<cv::Point3f> chessboardCorners(const ChessboardSpec& spec);

/// The board's inner corners in an 8-bit grey, BGR or BGRA image, to subpixel precision and
/// in chessboardCorners' order (so corner 0 is the board frame's origin whichever way the
/// board is turned). nullopt when the whole board is not visible. Throws Error on an empty
/// image, an image of another depth or channel count, or a bad spec.
std::optional<std::vector<cv::Point2f>> findChessboard(const cv::Mat& image, const ChessboardSpec& spec);

}  // namespace apprentice::vision
